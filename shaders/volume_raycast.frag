#version 450 core
// Pass 3: march each pixel's ray through the spherical volume texture between its entry and
// exit, stop at the G-buffer surface, composite front to back with premultiplied alpha.
//
// Variants (#define), so that each program holds only the code its settings run (on a SIMD
// software rasteriser such as llvmpipe every branch of a loop body costs, taken or not):
//   PAPER          the paper's method: N equidistant samples per ray; otherwise adaptive
//   SKIPPING       adaptive: jump over layers the brick columns mark as invisible
//   PREINTEGRATED  adaptive: segments from the pre-integrated table
//   TIME_BLEND     blend the next time step in by uTimeFraction
//   TRANSLUCENT    the globe's surface is a translucent layer on the ray, not a cut
//   NON_UNIFORM    some axis is non-uniform (common_volume.glsl)
//   ISO            adaptive: isosurfaces (uIso), with the volume or alone (uShowVolume)
//   NO_FACES       adaptive, an experiment: in visible layers, steps of uStepVoxels cells in
//                  every direction, no level or face stops (RayCastSettings::faceStops)
#include "common_camera.glsl"
#include "common_volume.glsl"
#include "common_composite.glsl"

layout(binding = ATMO_RAYCAST_ENTRY) uniform sampler2D uEntry;  // bounding-mesh depths (reversed-Z): entry 0 and
layout(binding = ATMO_RAYCAST_EXIT) uniform sampler2D uExit;   // exit 1 where the mesh does not cover the pixel
layout(binding = ATMO_RAYCAST_SURFACE) uniform sampler2D uSurface;   // G-buffer position (w = 1 on surfaces)
layout(binding = ATMO_RAYCAST_TRANSFER) uniform sampler1D uTransfer;  // linear RGB, opacity per voxel length
layout(binding = ATMO_RAYCAST_SURFACE_COLOR) uniform sampler2D uSurfaceColor;  // G-buffer colour (translucent globe)
layout(binding = ATMO_RAYCAST_PREINTEGRATED) uniform sampler2D uPreint;  // pre-integrated segments (front x, back x)
layout(binding = ATMO_RAYCAST_LEVEL_HEIGHTS) uniform sampler1D uLevelHeights;  // level j's altitude, metres (texelFetch)
layout(binding = ATMO_RAYCAST_LON_FACES) uniform sampler1D uLonFaces;  // (sin, cos) of each meridian face
layout(binding = ATMO_RAYCAST_LAT_FACES) uniform sampler1D uLatFaces;  // (sin, cos) of each parallel face
// Per brick column and layer: the nearest layer at or below, and at or above, that may hold
// something visible (0xFFFF: none).
layout(binding = ATMO_RAYCAST_NEAREST_VISIBLE) uniform usampler3D uNearestVisible;

layout(location = 0) out vec4 outColor;  // premultiplied
// x: samples taken; y: the surface was composited into the ray; z: the ray's first isosurface
// hit, metres from the camera (0: none); w: that hit's normal, octahedral, 12 bits a side.
layout(location = 1) out vec4 outStats;

float gFirstHit = 0.0;  // ISO: outStats.z and .w
vec3 gFirstNormal = vec3(0.0);

const float BRICK = float(ATMO_BRICK_SIZE);
const float SAG = 0.1;  // largest sag of a step below its chord, in uStepVoxels layers

// The value at a grid index as a transfer-function coordinate (x, 0…1 across its range) and
// its interpolated validity (y; valid where ≥ 0.5).
vec2 classifyIndex(vec3 index) {
    vec2 sv = storedValue(index);
    return vec2(transferCoordinate(sv.x, uTfMin, uTfMax), sv.y);
}

#ifdef PAPER

// Adds the sample at `uvs` standing for a segment `dt` long to `acc`.
void integrate(vec3 uvs, float dt, float voxelLength, inout vec4 acc) {
    vec2 c = classifyIndex(gridIndex(uvs));
    if (c.y < 0.5 || c.x < 0.0 || c.x > 1.0) return;  // missing, or outside the range
    // Opacity is per voxel length: corrected for the segment this sample stands for.
    compositeSample(textureLod(uTransfer, c.x, 0.0), dt / voxelLength, acc);
}

// The paper: N equidistant samples between entry and exit, nothing skipped. A part of the ray
// gets its share of them.
int march(vec3 d, float tEnter, float tExit, float share, inout vec4 acc) {
    int samples = 0;
    int n = max(int(ceil(float(uSamples) * share)), 1);
    float dt = (tExit - tEnter) / float(n);
    for (int i = 0; i < n; ++i) {
        float t = tEnter + (float(i) + 0.5) * dt;
        VolumePoint pt = locate(t * d);
        if (!insideVolume(pt.uvs)) continue;
        integrate(pt.uvs, dt, voxelLengthAlong(pt, d), acc);
        ++samples;
    }
    return samples;
}

#else  // adaptive

// Adds a segment `voxels` voxel lengths long whose value and validity run linearly from front
// to back (classifyIndex() results): where one end is missing, only the part up to where the
// validity falls through ½ counts, as for a sample. Only the part whose value lies in
// the transfer function's range counts. Pre-integrated: the table holds the exact integral
// for one voxel length, scaled to others by the power law (exact for the opacity, whose
// optical depth is linear in the length; for the colour exact when the value is constant).
// Otherwise the transfer function at the mean value stands for the segment. Straight-line
// code: every case is a select.
void addSegment(vec2 front, vec2 back, float voxels, inout vec4 acc) {
    // Validity runs linearly too: only the part where it is at least ½ counts.
    bool validFront = front.y >= 0.5, validBack = back.y >= 0.5;
    float gd = back.y - front.y;
    float u = validFront == validBack ? 1.0 : clamp((0.5 - front.y) / gd, 0.0, 1.0);
    float xf = validFront ? front.x : mix(front.x, back.x, u);
    float xb = validBack ? back.x : mix(front.x, back.x, u);
    voxels *= validFront == validBack ? (validFront ? 1.0 : 0.0) : (validFront ? u : 1.0 - u);
    float dx = xb - xf;
    bool level = abs(dx) < 1e-12;
    float inv = 1.0 / (level ? 1.0 : dx);
    float u0 = -xf * inv, u1 = (1.0 - xf) * inv;
    bool inRange = xf >= 0.0 && xf <= 1.0;
    float lo = level ? (inRange ? 0.0 : 1.0) : max(min(u0, u1), 0.0);
    float hi = level ? 1.0 : min(max(u0, u1), 1.0);
    voxels *= max(hi - lo, 0.0);
    float cf = clamp(xf + lo * dx, 0.0, 1.0), cb = clamp(xf + hi * dx, 0.0, 1.0);
#ifdef PREINTEGRATED
    vec4 s = textureLod(uPreint, vec2(cf, cb), 0.0);
#else
    vec4 tf = textureLod(uTransfer, 0.5 * (cf + cb), 0.0);
    vec4 s = vec4(tf.rgb * tf.a, tf.a);
#endif
    float alpha = 1.0 - pow(max(1.0 - s.a, 1e-30), voxels);
    s.rgb *= s.a > 1e-6 ? alpha / s.a : voxels;
    acc += (1.0 - acc.a) * vec4(s.rgb, alpha);
}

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

// r0² − r², r the radius of level j (R + h_j·k), without Earth-sized squares. The bottom and
// top levels are the shells clipToShells() cuts the ray to, the same numbers: a level root and
// a clip root of one sphere must not differ by rounding.
float levelC(int j) {
    if (j == 0) return uShellC.x;
    if (j == int(uCells.z)) return uShellC.y;
#ifdef NON_UNIFORM
    float hk = texelFetch(uLevelHeights, j, 0).r * uExaggeration;
#else
    float hk = (uBottom + float(j) * (uTop - uBottom) / uCells.z) * uExaggeration;
#endif
    return (uOriginLift - hk) * (2.0 * uRadius + uOriginLift + hk);
}

// The lon/lat walls only: between the shells the altitude is known to be inside.
bool insideWalls(vec3 uvs) {
    return all(greaterThanEqual(uvs.xy, vec2(0.0))) && all(lessThanEqual(uvs.xy, vec2(1.0)));
}

vec3 indexAt(vec3 uvs) {
    return gridIndex(vec3(uvs.xy, clamp(uvs.z, 0.0, 1.0)));
}

// (sin, cos) of the angle a + δ from a's (sin, cos), for |δ| within a cell or so (the series'
// first omitted terms, δ⁷/5040 and δ⁸/40320, are below float precision for cells up to 10°).
vec2 turned(vec2 sc, float delta) {
    float d2 = delta * delta;
    float s = delta * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0));
    float c = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0));
    return vec2(sc.x * c + sc.y * s, sc.y * c - sc.x * s);
}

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
    int lonFaces = int(uCells.x) + 1;
    int ahead = (w.x * d.y - w.y * d.x) > 0.0 ? int(floor(index.x + 1e-3)) + 1
                                              : int(ceil(index.x - 1e-3)) - 1;
    int i = ahead;
    if (uGlobal != 0) i = i < 0 ? i + lonFaces - 1 : (i > lonFaces - 1 ? i - lonFaces + 1 : i);
    if (i >= 0 && i < lonFaces) {
#ifdef NON_UNIFORM
        vec2 sc = texelFetch(uLonFaces, i, 0).rg;
#else
        float horizontal = pt.cosLat * pt.rho;
        vec2 sc = turned(vec2(w.y, w.x) / max(horizontal, 1e-30),
                         (float(ahead) - index.x) * uWidth / uCells.x);
#endif
        vec2 n = vec2(-sc.x, sc.y);
        float den = dot(n, d.xy);
        float s = abs(den) > 1e-12 ? -dot(n, w.xy) / den : -1.0;
        if (s > 0.0 && dot(w.xy + s * d.xy, sc.yx) > 0.0) {
            best = t + s;
            axis = 0;
            face = float(i);
        }
    }
    int latFaces = int(uCells.y) + 1;
    int j = dot(d, pt.north) > 0.0 ? int(floor(index.y + 1e-3)) + 1 : int(ceil(index.y - 1e-3)) - 1;
    if (j >= 0 && j < latFaces) {
        float sinLat = pt.up.z, cosLat = pt.cosLat;
#ifdef NON_UNIFORM
        vec2 sc = texelFetch(uLatFaces, j, 0).rg;  // sin φ, cos φ
#else
        vec2 sc = turned(vec2(sinLat, cosLat), (float(j) - index.y) * uHeight / uCells.y);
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
                face = float(j);
            }
        }
    }
    return best;
}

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
    float cosHere = max(pt.cosLat, 1e-4);
    float cosFar = max(pt.cosLat * turn.x - abs(pt.up.z) * turn.y, 1e-4);
    float side = 0.95 * BRICK * min(size.x / cosHere * cosFar, size.y);
    float across = sqrt(max(1.0 - dot(d, pt.up) * dot(d, pt.up), 0.0));
    return side / max(across, 1e-6);
}

ivec2 columnOf(vec3 index) {
    return ivec2(clamp(floor(index.xy / BRICK), vec2(0.0), uColumnCount - 1.0));
}

// The adaptive march: the ray steps from level sphere to level sphere and from cell face to
// cell face, each crossing found exactly as the root of a quadratic (or a plane), so every kink
// of the data's interpolation lies on a segment end and between two ends the value runs
// (nearly) linearly: what pre-integration assumes. A step never crosses more than uStepVoxels
// cells sideways. Each sample serves two segments; a segment's length in voxels is its
// grid-index length.
//
// The ray is clipped to the shells exactly (the bounding mesh is only a conservative hull):
// [a, b), less (g0, g1) where it passes below the bottom. The inner loop holds the common step,
// jumps over invisible layers included; the outer loop handles what is rare: the gap, and
// walls. The march is split into clipToShells, frontAt, stepFrom and crossWall below.

// The ray as t ↦ tEnter + t in the local frame at the mesh origin:
// ρ² − r² = t² + 2·bq·t + q2 + (r0² − r²), with no term of Earth-radius size squared.
struct Ray {
    vec3 d;
    float tEnter, bq, q2;
};

// Where the march stands: the parameter, the point, its grid index and layer, whether it is
// inside the lon/lat walls, and its classified value (classifyIndex(); zero outside).
struct Front {
    float t;
    VolumePoint pt;
    vec3 index;
    int layer;
    bool inside;
    vec2 value;
};

// The far end of one step, and the step's length in voxels.
struct StepEnd {
    float t;
    VolumePoint pt;
    vec3 index;
    int layer;
    bool inside;
    float voxels;
};

// The part of the ray inside the shells: [a, b), less (g0, g1) where it passes below the
// bottom (g0 = g1 = b: no gap). False when it misses the top shell.
bool clipToShells(Ray ray, float length, out float a, out float b, out float g0, out float g1) {
    float top0, top1, bottom0, bottom1;
    if (!roots(ray.bq, ray.q2 + uShellC.y, top0, top1)) return false;
    a = max(top0, 0.0);
    b = min(top1, length);
    g0 = b;
    g1 = b;
    if (roots(ray.bq, ray.q2 + uShellC.x, bottom0, bottom1) && bottom1 > a) {
        g0 = min(max(bottom0, a), b);
        g1 = min(bottom1, b);
    }
    return b > a;
}

Front frontAt(Ray ray, float t, int lastLayer) {
    Front f;
    f.t = t;
    f.pt = locate((ray.tEnter + t) * ray.d);
    f.index = indexAt(f.pt.uvs);
    f.layer = clamp(int(floor(f.index.z)), 0, lastLayer);
    f.inside = insideWalls(f.pt.uvs);
    f.value = f.inside ? classifyIndex(f.index) : vec2(0.0);
    return f;
}

// Where one step from `f` may go: in a layer that may hold something visible, to the next
// level (down through the layer's bottom before the ray's closest approach to the centre, up
// through its top after), no farther than the next cell face sideways (the data's
// interpolation kinks there too) and at most uStepVoxels cells sideways. In one that holds
// nothing within a brick sideways (`visible` false), on to the next layer that may, or as far
// as the ray stays within that brick: that segment adds nothing.
StepEnd stepFrom(Front f, Ray ray, float tEnd, vec2 brickTurn, int lastLayer, out bool visible) {
    vec3 d = ray.d;
    bool down = f.t < -ray.bq;
    vec3 cell = cellSize(f.pt.uvs) * metresPerUnit(f.pt);
    float upward = abs(dot(d, f.pt.up));
    float across = sqrt(max(1.0 - upward * upward, 0.0));
    float cap = uStepVoxels * min(cell.x, cell.y) / max(across, 1e-6);
    // A straight ray's height is not linear along it: it sags below its chord by
    // across²·L²/(8ρ) over a step L, and the value, linear in height within a layer, with it.
    // The sag is held to SAG·uStepVoxels of the layer's height (coarse cells, long grazing
    // paths: docs/RENDERING.md, "Numerical stability"); on fine grids the sideways cap is the
    // shorter.
    cap = min(cap, sqrt(8.0 * SAG * uStepVoxels * cell.z * f.pt.rho) / max(across, 1e-6));
    // At a validity edge (some of the cell's corners missing) a quarter of that: validity is
    // trilinear, and a long step can pass a valid corner with both ends missing (addEdgeStep).
    if (f.value.y > 0.0 && f.value.y < 1.0) cap *= 0.25;
    int level = down ? f.layer : f.layer + 1;
    visible = true;
#ifdef SKIPPING
    uvec2 nearest = texelFetch(uNearestVisible, ivec3(columnOf(f.index), f.layer), 0).rg;
    int next = int(down ? nearest.x : nearest.y);
    visible = !f.inside || next == f.layer;
    if (!visible) {
        // Its top level going down, its bottom going up; none: out of the shells.
        level = next == 0xFFFF ? (down ? -1 : lastLayer + 2) : (down ? next + 1 : next);
        cap = sidewaysReach(f.pt, d, brickTurn);
    }
#endif
#ifdef NO_FACES
    // Visible: no level or face is sought; the step is also bounded vertically.
    if (visible) {
        cap = min(cap, uStepVoxels * cell.z / max(upward, 1e-6));
        level = -1;
    }
#endif
    float lo, hi;
    bool hit = level >= 0 && level <= lastLayer + 1 &&
               roots(ray.bq, ray.q2 + levelC(clamp(level, 0, lastLayer + 1)), lo, hi);
    // Down and the level not reached: the ray turns first, at its closest approach.
    bool reaches = down ? hit && lo > f.t : hit;
    // Up, a level already behind the front (its root rounds below f.t) is crossed here and now,
    // with no step back; the top one behind: the ray has left the shells.
    float tLevel = down ? (reaches ? lo : -ray.bq)
                        : (hit ? (hi > f.t ? hi : (level > lastLayer ? tEnd : f.t)) : tEnd);
#ifdef NO_FACES
    if (visible) tLevel = tEnd;
#endif
    int faceAxis;
    float face;
#ifdef NO_FACES
    float tFace = 3.0e38;
    faceAxis = -1;
    face = 0.0;
#else
    float tFace = visible ? nextFace(f.pt, f.index, d, f.t, faceAxis, face) : 3.0e38;
#endif
    StepEnd e;
    e.t = min(min(min(tLevel, tFace), f.t + cap), tEnd);
    bool onLevel = reaches && tLevel <= e.t;
    bool onFace = tFace <= e.t;
    e.pt = locate((ray.tEnter + e.t) * d);
    e.index = indexAt(e.pt.uvs);
    if (onLevel) e.index.z = float(level);
    if (onFace && faceAxis == 0) e.index.x = face;
    if (onFace && faceAxis == 1) e.index.y = face;
    // The layer follows the level crossings: a step that stops short of the level it sought
    // has not left the layers between. The located height alone would not do: near a level it
    // and the level's root are two float computations that may disagree, and a front put back
    // below the level it has just crossed finds that level's root behind it, steps back to it,
    // and the march can cycle between a face and the level until MAX_STEPS, adding voxels each
    // time (the sparkles of docs/RENDERING.md, "Numerical stability").
    int lowest = down ? clamp(level, 0, f.layer) : f.layer;
    int highest = down ? f.layer : clamp(level - 1, f.layer, lastLayer);
#ifdef NO_FACES
    if (visible && !down) highest = lastLayer;  // no level sought: the step may cross several
#endif
    e.layer = onLevel ? clamp(down ? level - 1 : level, 0, lastLayer)
                      : clamp(int(floor(e.index.z)), lowest, highest);
    e.inside = insideWalls(e.pt.uvs);
    e.voxels = visible ? length(indexDelta(f.index, e.index)) : 0.0;
    return e;
}

#ifdef ISO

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
    float value = uNormalized != 0 ? uNormMin + sv.r * uNormRange : sv.r;
    return vec2(transferCoordinate(value, uTfMin, uTfMax), sv.g);
}

// As classifyIndex() classifies: (transfer coordinate, validity), each step trilinear and the
// two blended as storedValue() blends them.
vec2 exactIndex(vec3 index) {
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
    float value = uNormalized != 0 ? uNormMin + sum.r * uNormRange : sum.r;
    return vec2(transferCoordinate(value, uTfMin, uTfMax), sum.g);
}

vec2 valueOnRay(Ray ray, float t, out VolumePoint pt, out vec3 index) {
    pt = locate((ray.tEnter + t) * ray.d);
    index = indexAt(pt.uvs);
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

#define SEGMENT(t0, t1, v0, v1, i0, i1, voxels) isoSegment(ray, t0, t1, v0, v1, i0, i1, voxels, acc)
#else
#define SEGMENT(t0, t1, v0, v1, i0, i1, voxels) addSegment(v0, v1, voxels, acc)
#endif

// A step across a wall: the inside part, from the inside end to the crossing, found by the
// secant of the coordinate that leaves [0, 1] (lon and lat are all but linear over a step),
// its value running from the inside end's to the value at the crossing (a valid corner just
// inside the wall counts, as it does for the reference); the march then stands at the step's
// end.
Front crossWall(Ray ray, Front f, StepEnd w, inout vec4 acc) {
    vec2 back = f.inside ? vec2(0.0) : classifyIndex(w.index);
    vec2 inner = f.inside ? f.pt.uvs.xy : w.pt.uvs.xy;
    vec2 outer = f.inside ? w.pt.uvs.xy : f.pt.uvs.xy;
    vec2 edge = clamp(outer, 0.0, 1.0);
    vec2 span = outer - inner;
    vec2 share = vec2(abs(span.x) > 1e-12 ? (edge.x - inner.x) / span.x : 1.0,
                      abs(span.y) > 1e-12 ? (edge.y - inner.y) / span.y : 1.0);
    float part = clamp(min(share.x, share.y), 0.0, 1.0);
    vec3 innerIndex = f.inside ? f.index : w.index;
    vec3 outerIndex = f.inside ? w.index : f.index;
    vec3 wallIndex = innerIndex + part * indexDelta(innerIndex, outerIndex);
    wallIndex.y = clamp(wallIndex.y, 0.0, uCells.y);
    if (uGlobal == 0) wallIndex.x = clamp(wallIndex.x, 0.0, uCells.x);
    vec2 atWall = classifyIndex(wallIndex);
    vec2 v = f.inside ? f.value : back;
    float tWall = f.inside ? mix(f.t, w.t, part) : mix(w.t, f.t, part);
    SEGMENT(f.inside ? f.t : tWall, f.inside ? tWall : w.t, f.inside ? v : atWall,
            f.inside ? atWall : v, f.inside ? innerIndex : wallIndex,
            f.inside ? wallIndex : innerIndex, w.voxels * part);
    return Front(w.t, w.pt, w.index, w.layer, !f.inside, back);
}

// A step inside the walls whose ends are both plainly valid or both plainly missing (no
// corner of the data's validity edge can lie between them).
bool plainStep(vec2 front, vec2 back) {
    return (front.y >= 0.5 && back.y >= 0.5) || (front.y == 0.0 && back.y == 0.0);
}

// A step inside the walls that is not plain (plainStep): an end invalid but with valid corners,
// or the ends disagreeing. The data's validity edge runs through it, and validity, trilinear in
// the cell, need not be linear along the step: a step with both ends just missing can cross a
// corner of valid data. Such a step is split in quarters, so that each finds its own crossing
// of ½ (missing beside valid, the hard case: max 30 -> 11, RMSE 0.65 -> 0.28; halves gave
// 0.36). It is rare, and march() runs it outside its inner loop: there a SIMD rasteriser would
// run the four quarters, unrolled, on every step of every ray (measured on llvmpipe, the
// storm view's ray cast at 640x360: ~750 -> ~355 ms; docs/BENCHMARKS.md, "Session 15").
void addEdgeStep(Ray ray, Front f, StepEnd e, vec2 back, inout vec4 acc) {
    vec3 delta = indexDelta(f.index, e.index);
    vec2 prev = f.value;
    for (int q = 1; q <= 4; ++q) {
        vec2 next = q == 4 ? back : classifyIndex(f.index + 0.25 * float(q) * delta);
        SEGMENT(mix(f.t, e.t, 0.25 * float(q - 1)), mix(f.t, e.t, 0.25 * float(q)), prev, next,
                f.index + 0.25 * float(q - 1) * delta, f.index + 0.25 * float(q) * delta,
                0.25 * e.voxels);
        prev = next;
    }
}

bool opaque(vec4 acc) {
    return uEarlyStop != 0 && acc.a >= OPAQUE;
}

int march(vec3 d, float tEnter, float tExit, float share, inout vec4 acc) {
    Ray ray;
    ray.d = d;
    ray.tEnter = tEnter;
    vec3 qb = uToLocal * (tEnter * d - uOriginRel);
    vec3 dq = uToLocal * d;
    ray.bq = dot(qb, dq) + uOriginRadius * dq.z;
    ray.q2 = dot(qb, qb) + 2.0 * uOriginRadius * qb.z;
    float a, b, g0, g1;
    if (!clipToShells(ray, tExit - tEnter, a, b, g0, g1)) return 0;

    int samples = 0;
    int lastLayer = int(uCells.z) - 1;
    float brickSpan = min(2.0 * BRICK * uMinCell.y * uHeight, 1.5707963);
    vec2 brickTurn = vec2(cos(brickSpan), sin(brickSpan));
    Front f;
    f.t = a;
    bool relocate = true;
    bool wall = false;  // a step whose far end lies across a wall, left for the outer loop
    bool edge = false;  // a step across the validity edge (addEdgeStep), left for it too
    StepEnd w;
    vec2 wBack;         // the edge step's far value
    int steps = 0;
    // The outer loop handles what is rare: the gap below the bottom, walls and validity edges.
    // The inner loop holds the common step, jumps over invisible layers included. Walls and
    // the gap take at most a few rounds; edges are bounded by the steps, which they count.
    for (int round = 0; round < 16 && steps < MAX_STEPS;) {
        if (wall) {
            f = crossWall(ray, f, w, acc);
            ++samples;
            wall = false;
        }
        if (edge) {
            addEdgeStep(ray, f, w, wBack, acc);
            ++samples;
            ++steps;
            f = Front(w.t, w.pt, w.index, w.layer, w.inside, wBack);
            edge = false;
        } else {
            ++round;
        }
        if (f.t >= g0 && f.t < g1) {
            f.t = g1;
            relocate = true;
        }
        float tEnd = f.t < g0 ? g0 : b;
        if (f.t >= tEnd || opaque(acc)) break;
        if (relocate) {
            f = frontAt(ray, f.t, lastLayer);
            relocate = false;
        }
        for (; steps < MAX_STEPS; ++steps) {
            bool visible;
            StepEnd e = stepFrom(f, ray, tEnd, brickTurn, lastLayer, visible);
            if (e.inside != f.inside) {
                wall = true;
                w = e;
                break;
            }
            vec2 back = e.inside ? classifyIndex(e.index) : vec2(0.0);
            // (An invisible step adds nothing: it needs no split.)
            if (visible && e.inside && !plainStep(f.value, back)) {
                edge = true;
                w = e;
                wBack = back;
                break;
            }
            if (e.inside) SEGMENT(f.t, e.t, f.value, back, f.index, e.index, e.voxels);
            samples += visible && e.inside ? 1 : 0;
            f = Front(e.t, e.pt, e.index, e.layer, e.inside, back);
            if (f.t >= tEnd || opaque(acc)) break;
        }
    }
    return samples;
}

#endif

// A pixel without volume leaves the target as cleared (zero). How it leaves was measured on
// llvmpipe (A/B of shader copies, docs/DEVELOPING.md): the adaptive march is 7-9 % faster when
// such a pixel returns, since a discarded pixel still keeps the march's loops running as far as
// its own conditions say; the paper's fixed-count loop is ~3 % faster with a discard.
#ifdef PAPER
#define NO_VOLUME discard
#else
#define NO_VOLUME return
#endif

void main() {
    outColor = vec4(0.0);
    outStats = vec4(0.0);
    ivec2 px = ivec2(gl_FragCoord.xy);
    float exitDepth = texelFetch(uExit, px, 0).r;
    if (exitDepth >= 1.0) NO_VOLUME;
    float entryDepth = texelFetch(uEntry, px, 0).r;
    vec3 d = cameraRayDirection(gl_FragCoord.xy);
    // Depth z lies uNear / z along the view axis; the ray's parameter divides by d's share of it.
    float perAxis = uNear / dot(d, uCamForward);
    float tEnter = (uInside != 0 || entryDepth <= 0.0) ? 0.0 : perAxis / entryDepth;
    float tExit = perAxis / exitDepth;
    // The G-buffer pixel holding this ray's centre (the march may run at reduced resolution).
    ivec2 spx = ivec2(gl_FragCoord.xy * uSurfaceScale);
    vec4 surface = texelFetch(uSurface, spx, 0);
    float tSurface = surface.w != 0.0 ? length(surface.xyz) : 3.0e38;
    vec4 acc = vec4(0.0);
    int samples = 0;
    float crossed = 0.0;
#ifndef TRANSLUCENT
    // The paper's three depth cases against an opaque surface.
    if (tSurface <= tEnter) NO_VOLUME;       // case 1: the volume is hidden
    tExit = min(tExit, tSurface);          // case 2: partly hidden, exit moves to the surface
    if (tExit <= tEnter) NO_VOLUME;          // case 3: not hidden
    samples = march(d, tEnter, tExit, 1.0, acc);
#else
    // A translucent globe: the surface is one more layer on the ray, composited where the ray
    // crosses it, so what lies below (ocean depths, subsurface data) shows through: the ray in
    // front of the surface, the surface, the ray behind it.
    if (tExit <= tEnter) NO_VOLUME;
    float full = tExit - tEnter;
    vec4 ground = vec4(texelFetch(uSurfaceColor, spx, 0).rgb * uSurfaceAlpha, uSurfaceAlpha);
    float cut = clamp(tSurface, tEnter, tExit);
    if (cut > tEnter) samples = march(d, tEnter, cut, (cut - tEnter) / full, acc);
    if (tSurface < tExit) {
        acc += (1.0 - acc.a) * ground;
        crossed = 1.0;
        samples += march(d, cut, tExit, (tExit - cut) / full, acc);
    }
#endif
#ifdef ISO
    resolveHits(d, acc);
#endif
    outColor = acc;
    // y: the surface was composited into this ray (the present pass must not add it again).
#ifdef ISO
    outStats = vec4(float(samples), crossed, gFirstHit, gFirstHit > 0.0 ? packNormal(gFirstNormal) : 0.0);
#else
    outStats = vec4(float(samples), crossed, 0.0, 0.0);
#endif
}
