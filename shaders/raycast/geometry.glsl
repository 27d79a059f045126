// The adaptive march's geometry: level spheres, cell faces and brick columns along a ray, each
// crossing the root of a quadratic in its stable form (volume_raycast.frag).

// The roots of a t² + 2b t + c = 0 in their stable forms, r1 = q / a and r2 = c / q with
// q = −(b + sign(b)·√disc), neither of which cancels; `none` stands for a root that is not
// there (a = 0, or q = 0). False when disc = b² − ac < 0.
bool stableRoots(float a, float b, float c, float none, out float r1, out float r2) {
    float disc = b * b - a * c;
    float q = -(b + (b >= 0.0 ? 1.0 : -1.0) * sqrt(max(disc, 0.0)));
    r1 = abs(a) > 1e-12 ? q / a : none;
    r2 = q != 0.0 ? c / q : none;
    return disc >= 0.0;
}

// The roots of t² + 2bt + c = 0, ordered; false when there are none.
bool roots(float b, float c, out float lo, out float hi) {
    float r1, r2;
    bool real = stableRoots(1.0, b, c, 0.0, r1, r2);
    lo = min(r1, r2);
    hi = max(r1, r2);
    return real;
}

// r0² − r², r the radius of the sphere at height h (R + h·k, h true altitude in metres),
// without Earth-sized squares.
float sphereC(float h) {
    float hk = h * uExaggeration;
    return (uOriginLift - hk) * (2.0 * uRadius + uOriginLift + hk);
}

// The same of level j. The bottom and top levels are the shells clipToShells() cuts the ray
// to, the same numbers: a level root and a clip root of one sphere must not differ by rounding.
float levelC(int j) {
    if (j == 0) return uShellC.x;
    if (j == int(uCells.z)) return uShellC.y;
#ifdef NON_UNIFORM
    return sphereC(texelFetch(uLevelHeights, j, 0).r);
#else
    return sphereC(uBottom + float(j) * (uTop - uBottom) / uCells.z);
#endif
}

// The lon/lat walls only: between the shells the altitude is known to be inside.
bool insideWalls(vec3 uvs) {
    return all(greaterThanEqual(uvs.xy, vec2(0.0))) && all(lessThanEqual(uvs.xy, vec2(1.0)));
}

// The point's grid index; with COLUMNS its layer's height is kept in pt.layer.
vec3 indexAt(inout VolumePoint pt) {
    return gridIndexLayer(vec3(pt.uvs.xy, clamp(pt.uvs.z, 0.0, 1.0)), pt.layer);
}

// (sin, cos) of the angle a + δ from a's (sin, cos), for |δ| within a cell or so (the series'
// first omitted terms, δ⁷/5040 and δ⁸/40320, are below float precision for cells up to 10°).
vec2 turned(vec2 sc, float delta) {
    float d2 = delta * delta;
    float s = delta * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0));
    float c = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0));
    return vec2(sc.x * c + sc.y * s, sc.y * c - sc.x * s);
}

#ifdef LATTICE
// On a cone's lattice the faces are the plane's lines x = x_i and y = y_j, curved on the
// globe: the nearest ahead along each axis from the index's rate along the ray at pt (locate's
// ground axes over the cell's size). The lattice is all but linear across a cell (its scale
// changes by ~cell/R), so the estimate lands within a hair of the face, where the step's end
// is then put on it.
float nextFace(VolumePoint pt, vec3 index, vec3 d, float t, out int axis, out float face) {
#ifdef PAGED
    vec2 sp = pagedSpacing(index);
#else
    vec2 sp = vec2(1.0);
#endif
    vec2 size = metresPerUnit(pt).xy / uCells.xy;  // (a lattice's axes are uniform)
    vec2 rate = vec2(dot(d, pt.east), dot(d, pt.north)) / size / sp;
    float best = 3.0e38;
    axis = -1;
    face = 0.0;
    for (int a = 0; a < 2; ++a) {
        if (abs(rate[a]) < 1e-20) continue;
        float l = index[a] / sp[a];
        float next = rate[a] > 0.0 ? floor(l + 1e-3) + 1.0 : ceil(l - 1e-3) - 1.0;
        if (next < 0.0 || next > floor(uCells[a] / sp[a] + 0.5)) continue;
        float s = (next - l) / rate[a];
        if (s > 0.0 && t + s < best) {
            best = t + s;
            axis = a;
            face = next * sp[a];
        }
    }
    return best;
}
#else
// Along the ray from pt (parameter t there), the nearest meridian and parallel cell faces
// ahead: a plane through the axis, and a cone (its roots in the stable form, c from the
// angle difference, so nothing cancels). Returns the parameter, 3e38 when none; `axis` and
// `face` say which. A face's (sin, cos) on a uniform axis is the point's own turned by the
// angle to the face, less than a cell (a texel fetch costs more on a software rasteriser);
// non-uniform axes look them up.
float nextFace(VolumePoint pt, vec3 index, vec3 d, float t, out int axis, out float face) {
    float best = 3.0e38;
    axis = -1;
    face = 0.0;
    vec3 w = pt.up * pt.rho;  // the point from the Earth's centre, scene axes
    // A paged volume's faces are those of the level drawn at the point (its cells are `sp` of
    // the file's; the interpolation kinks there only); on uniform axes, worked out in the
    // level's index and taken back to the file's (non-uniform ones keep the file's faces).
#if defined(PAGED) && !defined(NON_UNIFORM)
    vec2 sp = pagedSpacing(index);
#else
    vec2 sp = vec2(1.0);
#endif
    float cellsX = floor(uCells.x / sp.x + 0.5);
    int lonFaces = int(cellsX) + 1;
    float lx = index.x / sp.x;
    int ahead = (w.x * d.y - w.y * d.x) > 0.0 ? int(floor(lx + 1e-3)) + 1 : int(ceil(lx - 1e-3)) - 1;
    int i = ahead;
    if (uGlobal != 0) i = i < 0 ? i + lonFaces - 1 : (i > lonFaces - 1 ? i - lonFaces + 1 : i);
    if (i >= 0 && i < lonFaces) {
#ifdef NON_UNIFORM
        vec2 sc = texelFetch(uLonFaces, i, 0).rg;
#else
        float horizontal = pt.cosLat * pt.rho;
        vec2 sc = turned(vec2(w.y, w.x) / max(horizontal, 1e-30),
                         (float(ahead) * sp.x - index.x) * uWidth / uCells.x);
#endif
        vec2 n = vec2(-sc.x, sc.y);
        float den = dot(n, d.xy);
        float s = abs(den) > 1e-12 ? -dot(n, w.xy) / den : -1.0;
        if (s > 0.0 && dot(w.xy + s * d.xy, sc.yx) > 0.0) {
            best = t + s;
            axis = 0;
            face = float(i) * sp.x;
        }
    }
    int latFaces = int(floor(uCells.y / sp.y + 0.5)) + 1;
    float ly = index.y / sp.y;
    int j = dot(d, pt.north) > 0.0 ? int(floor(ly + 1e-3)) + 1 : int(ceil(ly - 1e-3)) - 1;
    if (j >= 0 && j < latFaces) {
        float sinLat = pt.up.z, cosLat = pt.cosLat;
#ifdef NON_UNIFORM
        vec2 sc = texelFetch(uLatFaces, j, 0).rg;  // sin φ, cos φ
#else
        vec2 sc = turned(vec2(sinLat, cosLat), (float(j) * sp.y - index.y) * uHeight / uCells.y);
#endif
        float qa = d.z * d.z - sc.x * sc.x;
        float qb = sc.y * sc.y * w.z * d.z - sc.x * sc.x * dot(w.xy, d.xy);
        float qc = pt.rho * pt.rho * (sinLat * sc.y - cosLat * sc.x) * (sinLat * sc.y + cosLat * sc.x);
        float r1, r2;
        if (stableRoots(qa, qb, qc, -1.0, r1, r2)) {
            // The smaller positive root on the face's own nappe (the sign of its latitude).
            bool ok1 = r1 > 0.0 && (w.z + r1 * d.z) * sc.x >= 0.0;
            bool ok2 = r2 > 0.0 && (w.z + r2 * d.z) * sc.x >= 0.0;
            float s = ok1 && ok2 ? min(r1, r2) : (ok1 ? r1 : (ok2 ? r2 : -1.0));
            if (s > 0.0 && t + s < best) {
                best = t + s;
                axis = 1;
                face = float(j) * sp.y;
            }
        }
    }
    return best;
}
#endif

// Grid-index step from one point to the next, the short way round a wrapping longitude.
vec3 indexDelta(vec3 from, vec3 to) {
    vec3 delta = to - from;
    if (uGlobal != 0) delta.x -= uCells.x * round(delta.x / uCells.x);
    return delta;
}

// How far along the ray it may go from pt and stay within one brick sideways, so inside the
// neighbourhood a brick column's visible layers describe. `turn`: cos and sin of two bricks'
// latitude span, so that the cosine two bricks poleward is cos(|φ| + δ) by the angle sum.
float sidewaysReach(VolumePoint pt, vec3 d, vec2 turn) {
    vec3 size = uMinCell * metresPerUnit(pt);
#ifdef LATTICE
    // A lattice's cell is smallest on the ground where the map scale is largest: this one's
    // size over the ratio of the largest scale to its own (m / m_max = scale·ρ / (m_max·R)).
    float side = 0.95 * BRICK * min(size.x, size.y) * (pt.scale * pt.rho * uLatticeTurn.z);
#else
    float cosHere = max(pt.cosLat, 1e-4);
    float cosFar = max(pt.cosLat * turn.x - abs(pt.up.z) * turn.y, 1e-4);
    float side = 0.95 * BRICK * min(size.x / cosHere * cosFar, size.y);
#endif
    float across = sqrt(max(1.0 - dot(d, pt.up) * dot(d, pt.up), 0.0));
    return side / max(across, 1e-6);
}

ivec2 columnOf(vec3 index) {
    return ivec2(clamp(floor(index.xy / BRICK), vec2(0.0), uColumnCount - 1.0));
}
