// Isosurfaces on the adaptive march (volume_raycast.frag with ISO): hits found per segment,
// composited in two halves, refined and shaded after the march. Uses steps.glsl and segment.glsl.

// Isosurfaces. A segment of the march lies within one cell (it stops at every face and level),
// where the data is trilinear; where f − v changes sign between its ends the surface crosses
// it. The crossing is refined on the ray itself (points located as the march locates them) by
// regula falsi with the Illinois rule, to 1e-4 of a voxel along the ray or as far as float
// allows, so a surface does not move with the step. Both ends must be valid: missing data ends
// a surface where its validity does (addEdgeStep splits validity edges in quarters).

// classifyIndex() with the trilinear weights in float: a texture unit's linear filter holds
// its weights to a few bits (8 on common GPUs), 1/256 of a cell, too coarse for a surface
// placed to 1e-4 of one. Eight fetches: only where a surface is refined or shaded.
// The stored (value, validity) of step s (0 current, 1 next) at integer index i (longitude
// wrapping or clamped, the rest clamped).
vec2 gridTexel(int s, ivec3 i) {
    ivec3 size = ivec3(uTexSize);
    i.x = uGlobal != 0 ? (i.x % size.x + size.x) % size.x : clamp(i.x, 0, size.x - 1);
    i.yz = clamp(i.yz, ivec2(0), size.yz - 1);
#ifdef PAGED
    return pagedSample(s, vec3(i));  // the chosen level's trilinear at the file's point
#endif
    float value = s == 0 ? texelFetch(uVolume, i, 0).r : texelFetch(uVolumeNext, i, 0).r;
    float valid = 1.0;
    if (inValidityBox(s, vec3(i))) {
        ivec3 b = i - ivec3(uValidityOrigin[s].xyz);
        valid = s == 0 ? texelFetch(uValidity, b, 0).r : texelFetch(uValidityNext, b, 0).r;
    }
    return vec2(value, valid);
}

// Grid point i classified: (transfer coordinate, validity), the steps blended there. Inside a
// cell where both steps are valid, the trilinear of these is exactIndex() exactly.
vec2 gridPoint(ivec3 i) {
    vec2 sv = gridTexel(0, i);
#ifdef TIME_BLEND
    sv = blendSteps(sv, gridTexel(1, i));
#endif
    float value = decodeStored(sv.r);
    return vec2(transferCoordinate(value, uTfMin, uTfMax), sv.g);
}

// As classifyIndex() classifies: (transfer coordinate, validity), each step trilinear and the
// two blended as storedValue() blends them.
vec2 exactIndex(vec3 at) {
    vec3 index = storedIndex(at);  // (storedValue's rule)
#ifdef PAGED
    // A paged volume's points are its bricks' at the level chosen there, not the file's: the
    // hardware's filter (a few bits of weight, docs/RENDERING.md "Bricks and the page table").
    vec2 sv = storedValue(at);
    return vec2(transferCoordinate(sv.r, uTfMin, uTfMax), sv.g);
#else
    vec3 base = floor(index);
    vec3 w = index - base;
    vec2 sum = vec2(0.0);
#ifdef TIME_BLEND
    vec2 sumNext = vec2(0.0);
#endif
    for (int c = 0; c < 8; ++c) {
        ivec3 o = ivec3(c & 1, (c >> 1) & 1, (c >> 2) & 1);
        vec3 f = mix(1.0 - w, w, vec3(o));
        sum += f.x * f.y * f.z * gridTexel(0, ivec3(base) + o);
#ifdef TIME_BLEND
        sumNext += f.x * f.y * f.z * gridTexel(1, ivec3(base) + o);
#endif
    }
#ifdef TIME_BLEND
    sum = blendSteps(sum, sumNext);
#endif
    sum.g = columnValidity(sum.g, at);
    float value = decodeStored(sum.r);
    return vec2(transferCoordinate(value, uTfMin, uTfMax), sum.g);
#endif
}

vec2 valueOnRay(Ray ray, float t, out VolumePoint pt, out vec3 index) {
    pt = locate((ray.tEnter + t) * ray.d);
    index = indexAt(pt);
    return exactIndex(index);
}

// Normalised position of fractional index x on axis a.
float axisPosition(int a, float x) {
#ifdef NON_UNIFORM
    if (uNonUniform[a] != 0) {
        int i0 = int(floor(x));
        float w = x - float(i0);
        if (a == 2) {
            int top = int(uCells.z);
            float h0 = texelFetch(uLevelHeights, clamp(i0, 0, top), 0).r;
            float h1 = texelFetch(uLevelHeights, clamp(i0 + 1, 0, top), 0).r;
            return (mix(h0, h1, w) - uBottom) / (uTop - uBottom);
        }
        if (a == 1) {
            int top = int(uCells.y);
            vec2 s0 = texelFetch(uLatFaces, clamp(i0, 0, top), 0).rg;
            vec2 s1 = texelFetch(uLatFaces, clamp(i0 + 1, 0, top), 0).rg;
            return (mix(atan(s0.x, s0.y), atan(s1.x, s1.y), w) - uSouth) / uHeight;
        }
        // Longitude: the faces' angles from the west edge; a wrapping axis counts whole turns.
        float turns = floor(x / uCells.x);
        float xr = x - turns * uCells.x;
        int j0 = clamp(int(floor(xr)), 0, int(uCells.x) - 1);
        float wx = xr - float(j0);
        vec2 s0 = texelFetch(uLonFaces, j0, 0).rg, s1 = texelFetch(uLonFaces, j0 + 1, 0).rg;
        // Each face's angle east of the west edge, near its uniform place (the west face itself
        // may round to just below 0 or 2π), and the next one a positive gap beyond.
        float guess = float(j0) / uCells.x * uWidth;
        float r0 = atan(s0.x, s0.y) - uWest - guess;
        float a0 = guess + r0 - TWO_PI * round(r0 / TWO_PI);
        float a1 = a0 + mod(atan(s1.x, s1.y) - atan(s0.x, s0.y), TWO_PI);
        return mix(a0, a1, wx) / uWidth + turns;
    }
#endif
    return x / uCells[a];
}

// The unit normal of the surface through `index`: central differences one cell either side
// (one-sided at the grid's edges), each divided by the physical distance it spans at the
// drawn exaggeration: the gradient in physical space, through the lon/lat/height Jacobian,
// not in index space.
vec3 isoNormal(VolumePoint pt, vec3 index, vec3 d) {
    vec3 metres = metresPerUnit(pt);
    vec3 g;
    for (int a = 0; a < 3; ++a) {
        vec3 e = vec3(0.0);
        e[a] = 1.0;
        vec3 lo = index - e, hi = index + e;
        if (a != 0 || uGlobal == 0) {
            lo[a] = max(lo[a], 0.0);
            hi[a] = min(hi[a], uCells[a]);
        }
        float span = (axisPosition(a, hi[a]) - axisPosition(a, lo[a])) * metres[a];
#ifdef COLUMNS
        // (The level's tilt over the terrain is left out: the normal shades, it places nothing.)
        if (a == 2)
            span = (columnHeight(index.xy, hi.z) - columnHeight(index.xy, lo.z)) * uExaggeration;
#endif
        g[a] = (exactIndex(hi).x - exactIndex(lo).x) / max(span, 1e-30);
    }
    vec3 n = g.x * pt.east + g.y * pt.north + g.z * pt.up;
    float len = length(n);
    n = len > 0.0 ? n / len : -d;
    return dot(n, d) > 0.0 ? -n : n;  // facing the camera
}

// Octahedral encoding, 12 bits a side, as one float holding an integer below 2^24.
float packNormal(vec3 n) {
    vec2 p = n.xy / (abs(n.x) + abs(n.y) + abs(n.z));
    if (n.z < 0.0) p = (1.0 - abs(p.yx)) * vec2(p.x >= 0.0 ? 1.0 : -1.0, p.y >= 0.0 ? 1.0 : -1.0);
    vec2 q = round(clamp(p * 0.5 + 0.5, 0.0, 1.0) * 4095.0);
    return q.x * 4096.0 + q.y;
}

// The root of f(t) − x in (t0, t1]. The ends are evaluated again with exact weights
// (exactIndex); where those do not differ in sign, a crossing the filtered values found
// (`filtered`, their g0 and g1) stands on them: a value within rounding of x at a shared end
// must count in one of the two segments, and the filtered values are what both segments see.
// Otherwise -1: no crossing.
float refineHit(Ray ray, float t0, float t1, float x, float tol, bool filtered, float g0,
                float g1) {
    VolumePoint p0, p1;
    vec3 i0, i1;
    float e0 = valueOnRay(ray, t0, p0, i0).x - x, e1 = valueOnRay(ray, t1, p1, i1).x - x;
    if ((e0 < 0.0) != (e1 < 0.0)) {
        g0 = e0;
        g1 = e1;
    } else if (!filtered) {
        return -1.0;
    }
    float lo = t0, hi = t1, glo = g0, ghi = g1;
    float t = t1;
    int side = 0;
    for (int it = 0; it < 24; ++it) {
        float tn = (lo * ghi - hi * glo) / (ghi - glo);
        tn = clamp(tn, lo, hi);
        bool converged = abs(tn - t) <= tol;
        t = tn;
        if (converged || hi - lo <= tol) break;
        VolumePoint pt;
        vec3 index;
        float g = valueOnRay(ray, t, pt, index).x - x;
        if ((g < 0.0) == (glo < 0.0)) {
            lo = t;
            glo = g;
            if (side == -1) ghi *= 0.5;
            side = -1;
        } else {
            hi = t;
            ghi = g;
            if (side == 1) glo *= 0.5;
            side = 1;
        }
    }
    return t;
}

// The classified values at the eight corners of the cell at `base` (integer index).
void cellCorners(vec3 base, out float corners[8]) {
    for (int c = 0; c < 8; ++c)
        corners[c] = gridPoint(ivec3(base) + ivec3(c & 1, (c >> 1) & 1, (c >> 2) & 1)).x;
}

float trilinear(float corners[8], vec3 w) {
    vec4 x = mix(vec4(corners[0], corners[2], corners[4], corners[6]),
                 vec4(corners[1], corners[3], corners[5], corners[7]), w.x);
    vec2 y = mix(x.xz, x.yw, w.y);
    return mix(y.x, y.y, w.z);
}

// Where a segment's ends lie on one side of x, the surface may still cross it twice inside
// (a thin gap in a cloud, a tower's wall grazed): along the segment's index path, straight
// within its cell, the trilinear value is a cubic in s ∈ [0, 1], whose extrema are the roots
// of a quadratic. Returns the s of an extremum lying across x from the ends (the two crossings
// are either side of it), or -1.
float hiddenCrossing(float corners[8], vec3 w0, vec3 dw, float x, bool endsBelow) {
    // The cubic from four points, u = 3s: Newton's forward differences.
    float f0 = trilinear(corners, w0), f1 = trilinear(corners, w0 + dw / 3.0);
    float f2 = trilinear(corners, w0 + 2.0 * dw / 3.0), f3 = trilinear(corners, w0 + dw);
    float d1 = f1 - f0, d2 = f2 - 2.0 * f1 + f0, d3 = f3 - 3.0 * f2 + 3.0 * f1 - f0;
    // f'(u) = A u² + B u + C.
    float A = 0.5 * d3, B = d2 - d3, C = d1 - 0.5 * d2 + d3 / 3.0;
    float r[2];
    int n = 0;
    if (abs(A) > 1e-12 * (abs(B) + abs(C))) {
        float disc = B * B - 4.0 * A * C;
        if (disc >= 0.0) {
            float q = -0.5 * (B + (B >= 0.0 ? 1.0 : -1.0) * sqrt(disc));
            r[0] = q / A;
            r[1] = q != 0.0 ? C / q : -1.0;
            n = 2;
        }
    } else if (abs(B) > 0.0) {
        r[0] = -C / B;
        n = 1;
    }
    for (int k = 0; k < n; ++k) {
        float sk = r[k] / 3.0;
        if (sk <= 0.0 || sk >= 1.0) continue;
        float g = trilinear(corners, w0 + sk * dw) - x;
        if ((g < 0.0) != endsBelow) return sk;
    }
    return -1.0;
}

// Hits are composited in two halves. During the march each hit's opacity goes into the ray at
// once (what lies behind is dimmed by it) with the weight its colour will have, (1 − α_ray)·α;
// its place and normal, and so its colour, are found after the march (resolveHits). Composited
// "over" is linear in the colour, so the result is the same, and the costly part (the root on
// the ray, six differences for the normal) runs once per hit after the loop instead of in it,
// where on a SIMD rasteriser every lane would wait while any one refines (measured on
// llvmpipe: docs/RENDERING.md, "Isosurfaces"). Within the march a segment is split at the
// secant's estimate of the hit, which moves the volume's share by less than the refinement.
const int MAX_HITS = 8;
float gHitT0[MAX_HITS], gHitT1[MAX_HITS];  // the bracket, metres from the camera
float gHitG0[MAX_HITS], gHitG1[MAX_HITS];  // the filtered values' differences at its ends
float gHitW[MAX_HITS];                     // the weight of the hit's colour
int gHitI[MAX_HITS];                       // the surface
int gHits = 0;

// The volume's part of a segment between two hits, or before the first, or after the last.
void volumePart(vec2 from, vec2 to, float voxels, inout vec4 acc) {
    if (uShowVolume != 0) addSegment(from, to, voxels, acc);
}

// A segment from t0 to t1 (values v0, v1, grid indices i0, i1; `voxels` long) with the
// surfaces it crosses: the volume's part up to each hit, the hit's opacity, the rest after the
// last; the hits are kept for resolveHits.
void isoSegment(Ray ray, float t0, float t1, vec2 v0, vec2 v1, vec3 i0, vec3 i1, float voxels,
                inout vec4 acc) {
    // This segment's hits: estimated place (fraction u), bracket, surface.
    float hitU[MAX_HITS], hitA[MAX_HITS], hitB[MAX_HITS], hitG0[MAX_HITS], hitG1[MAX_HITS];
    int hitS[MAX_HITS];
    int hits = 0;
    if (v0.y >= 0.5 && v1.y >= 0.5 && t1 > t0) {
        vec3 di = indexDelta(i0, i1);
        // The midpoint's value: the parabola through the ends and it tells whether the value
        // may turn back across a surface inside the segment (then the cell's cubic decides).
        float vm = classifyIndex(i0 + 0.5 * di).x;
        bool haveCorners = false;
        float corners[8];
        vec3 base = floor(i0 + 0.5 * di);
        base.yz = clamp(base.yz, vec2(0.0), uCells.yz - 1.0);
        if (uGlobal == 0) base.x = clamp(base.x, 0.0, uCells.x - 1.0);
        for (int i = 0; i < uIsoCount; ++i) {
            float x = transferCoordinate(uIso[i].x, uTfMin, uTfMax);
            float g0 = v0.x - x, g1 = v1.x - x;
            if ((g0 < 0.0) != (g1 < 0.0)) {
                if (hits < MAX_HITS) {
                    hitU[hits] = g0 / (g0 - g1);
                    hitA[hits] = t0;
                    hitB[hits] = t1;
                    hitG0[hits] = g0;
                    hitG1[hits] = g1;
                    hitS[hits] = i;
                    ++hits;
                }
                continue;
            }
            // Same side at both ends. The parabola p(s) through (0, g0), (½, gm), (1, g1) has
            // its extremum at s* = (3g0 − 4gm + g1) / (4(g0 − 2gm + g1)); where p(s*) comes
            // within the parabola's own bend of x, the exact cubic of the cell is asked.
            float gm = vm - x;
            float bend = g0 - 2.0 * gm + g1;
            float sStar = abs(bend) > 1e-30 ? (3.0 * g0 - 4.0 * gm + g1) / (4.0 * bend) : -1.0;
            if (!(sStar > 0.0 && sStar < 1.0)) continue;
            float pStar = g0 + sStar * (4.0 * gm - 3.0 * g0 - g1) + sStar * sStar * 2.0 * bend;
            if ((pStar < 0.0) == (g0 < 0.0) && abs(pStar) > abs(bend)) continue;
            if (!haveCorners) {
                cellCorners(base, corners);
                haveCorners = true;
            }
            float sx = hiddenCrossing(corners, i0 - base, di, x, g0 < 0.0);
            if (sx <= 0.0 || hits + 2 > MAX_HITS) continue;
            // The cubic is along the chord of the segment's index path; the ray itself bends
            // away from it (by the sag, docs/RENDERING.md): the turn is confirmed on the ray.
            VolumePoint pm;
            vec3 im;
            float gx = valueOnRay(ray, mix(t0, t1, sx), pm, im).x - x;
            if ((gx < 0.0) == (g0 < 0.0)) continue;
            for (int k = 0; k < 2; ++k) {
                float ga = k == 0 ? g0 : gx, gb = k == 0 ? gx : g1;
                float sa = k == 0 ? 0.0 : sx, sb = k == 0 ? sx : 1.0;
                hitU[hits] = mix(sa, sb, ga / (ga - gb));
                hitA[hits] = mix(t0, t1, sa);
                hitB[hits] = mix(t0, t1, sb);
                hitG0[hits] = 0.0;  // no filtered bracket: the exact values must bracket
                hitG1[hits] = 0.0;
                hitS[hits] = i;
                ++hits;
            }
        }
    }
    // In order along the ray (few: insertion sort).
    for (int a = 1; a < hits; ++a)
        for (int b = a; b > 0 && hitU[b - 1] > hitU[b]; --b) {
            float u = hitU[b]; hitU[b] = hitU[b - 1]; hitU[b - 1] = u;
            u = hitA[b]; hitA[b] = hitA[b - 1]; hitA[b - 1] = u;
            u = hitB[b]; hitB[b] = hitB[b - 1]; hitB[b - 1] = u;
            u = hitG0[b]; hitG0[b] = hitG0[b - 1]; hitG0[b - 1] = u;
            u = hitG1[b]; hitG1[b] = hitG1[b - 1]; hitG1[b - 1] = u;
            int j = hitS[b]; hitS[b] = hitS[b - 1]; hitS[b - 1] = j;
        }
    vec2 prev = v0;
    float prevU = 0.0;
    for (int h = 0; h < hits; ++h) {
        int i = hitS[h];
        vec2 at = vec2(transferCoordinate(uIso[i].x, uTfMin, uTfMax), 1.0);
        volumePart(prev, at, (hitU[h] - prevU) * voxels, acc);
        float alpha = uIsoColor[i].a;
        if (gHits < MAX_HITS && acc.a < 1.0) {
            gHitT0[gHits] = ray.tEnter + hitA[h];
            gHitT1[gHits] = ray.tEnter + hitB[h];
            gHitG0[gHits] = hitG0[h];
            gHitG1[gHits] = hitG1[h];
            gHitW[gHits] = (1.0 - acc.a) * alpha;
            gHitI[gHits] = i;
            ++gHits;
        }
        acc.a += (1.0 - acc.a) * alpha;
        prev = at;
        prevU = hitU[h];
    }
    volumePart(prev, v1, (1.0 - prevU) * voxels, acc);
}

// After the march: each kept hit refined on the ray, shaded with its normal, and its colour
// added with the weight it was given.
void resolveHits(vec3 d, inout vec4 acc) {
    Ray ray;
    ray.d = d;
    ray.tEnter = 0.0;
    for (int h = 0; h < gHits; ++h) {
        float t0 = gHitT0[h], t1 = gHitT1[h];
        bool filtered = gHitG0[h] != 0.0 || gHitG1[h] != 0.0;
        int i = gHitI[h];
        float x = transferCoordinate(uIso[i].x, uTfMin, uTfMax);
        // 1e-4 of the bracket, at most a voxel or two long.
        float t = refineHit(ray, t0, t1, x, 1e-4 * (t1 - t0), filtered, gHitG0[h], gHitG1[h]);
        if (t < 0.0) t = 0.5 * (t0 + t1);  // the cubic saw a crossing the located ends do not
        VolumePoint pt;
        vec3 index;
        valueOnRay(ray, t, pt, index);
        vec3 n = isoNormal(pt, index, d);
        float light = float(ATMO_ISO_AMBIENT_PERCENT) / 100.0;
        light += (1.0 - light) * abs(dot(n, d));
        acc.rgb += gHitW[h] * uIsoColor[i].rgb * light;
        if (h == 0) {
            gFirstHit = t;
            gFirstNormal = n;
        }
    }
}
