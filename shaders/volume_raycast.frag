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
//   NO_FACES       adaptive, an experiment: in visible layers, steps of uStepVoxels cells in
//                  every direction, no level or face stops (RayCastSettings::faceStops)
#include "common_camera.glsl"
#include "common_volume.glsl"
#include "common_composite.glsl"

layout(binding = ATMO_RAYCAST_ENTRY) uniform sampler2D uEntry;  // bounding-mesh depths (reversed-Z): entry 0 and
layout(binding = ATMO_RAYCAST_EXIT) uniform sampler2D uExit;   // exit 1 where the mesh does not cover the pixel
layout(binding = ATMO_RAYCAST_SURFACE) uniform sampler2D uSurface;   // G-buffer position (w = 1 on surfaces)
layout(binding = ATMO_RAYCAST_VOLUME) uniform sampler3D uVolume;    // (value, validity)
layout(binding = ATMO_RAYCAST_TRANSFER) uniform sampler1D uTransfer;  // linear RGB, opacity per voxel length
layout(binding = ATMO_RAYCAST_VOLUME_NEXT) uniform sampler3D uVolumeNext;  // the next time step, blended by uTimeFraction
layout(binding = ATMO_RAYCAST_SURFACE_COLOR) uniform sampler2D uSurfaceColor;  // G-buffer colour (translucent globe)
layout(binding = ATMO_RAYCAST_PREINTEGRATED) uniform sampler2D uPreint;  // pre-integrated segments (front x, back x)
layout(binding = ATMO_RAYCAST_LEVEL_HEIGHTS) uniform sampler1D uLevelHeights;  // level j's altitude, metres (texelFetch)
layout(binding = ATMO_RAYCAST_LON_FACES) uniform sampler1D uLonFaces;  // (sin, cos) of each meridian face
layout(binding = ATMO_RAYCAST_LAT_FACES) uniform sampler1D uLatFaces;  // (sin, cos) of each parallel face
// Per brick column and layer: the nearest layer at or below, and at or above, that may hold
// something visible (0xFFFF: none).
layout(binding = ATMO_RAYCAST_NEAREST_VISIBLE) uniform usampler3D uNearestVisible;

layout(location = 0) out vec4 outColor;  // premultiplied
layout(location = 1) out vec4 outStats;  // x: samples taken

const float BRICK = float(ATMO_BRICK_SIZE);
const float SAG = 0.1;  // largest sag of a step below its chord, in uStepVoxels layers

// The value at a grid index as a transfer-function coordinate (x, 0…1 across its range) and
// its interpolated validity (y; valid where ≥ 0.5).
vec2 classifyIndex(vec3 index) {
    vec3 tc = (index + 0.5) / uTexSize;
    vec2 sv = textureLod(uVolume, tc, 0.0).rg;
#ifdef TIME_BLEND
    sv = mix(sv, textureLod(uVolumeNext, tc, 0.0).rg, uTimeFraction);
#endif
    float value = uNormalized != 0 ? uNormMin + sv.r * uNormRange : sv.r;
    return vec2(transferCoordinate(value, uTfMin, uTfMax), sv.g);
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
    // trilinear, and a long step can pass a valid corner with both ends missing (addStep).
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

// A step across a wall: the inside part, from the inside end to the crossing, found by the
// secant of the coordinate that leaves [0, 1] (lon and lat are all but linear over a step),
// its value running from the inside end's to the value at the crossing (a valid corner just
// inside the wall counts, as it does for the reference); the march then stands at the step's
// end.
Front crossWall(Front f, StepEnd w, inout vec4 acc) {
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
    addSegment(f.inside ? v : atWall, f.inside ? atWall : v, w.voxels * part, acc);
    return Front(w.t, w.pt, w.index, w.layer, !f.inside, back);
}

// A step inside the walls. Where its ends are not both plainly valid or plainly missing (an
// end invalid but with valid corners, or the ends disagreeing) the data's validity edge runs
// through it, and validity, trilinear in the cell, need not be linear along the step: a step
// with both ends just missing can cross a corner of valid data. Such a step is split in
// quarters, so that each finds its own crossing of ½ (missing beside valid, the hard case:
// max 30 -> 11, RMSE 0.65 -> 0.28; halves gave 0.36).
void addStep(Front f, StepEnd e, vec2 back, inout vec4 acc) {
    bool plain = (f.value.y >= 0.5 && back.y >= 0.5) || (f.value.y == 0.0 && back.y == 0.0);
    if (plain) {
        addSegment(f.value, back, e.voxels, acc);
        return;
    }
    vec3 delta = indexDelta(f.index, e.index);
    vec2 prev = f.value;
    for (int q = 1; q <= 4; ++q) {
        vec2 next = q == 4 ? back : classifyIndex(f.index + 0.25 * float(q) * delta);
        addSegment(prev, next, 0.25 * e.voxels, acc);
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
    StepEnd w;
    int steps = 0;
    // The outer loop handles what is rare: the gap below the bottom, and walls. The inner loop
    // holds the common step, jumps over invisible layers included.
    for (int round = 0; round < 16; ++round) {
        if (wall) {
            f = crossWall(f, w, acc);
            ++samples;
            wall = false;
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
            if (e.inside) addStep(f, e, back, acc);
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
    vec4 surface = texelFetch(uSurface, px, 0);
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
    vec4 ground = vec4(texelFetch(uSurfaceColor, px, 0).rgb * uSurfaceAlpha, uSurfaceAlpha);
    float cut = clamp(tSurface, tEnter, tExit);
    if (cut > tEnter) samples = march(d, tEnter, cut, (cut - tEnter) / full, acc);
    if (tSurface < tExit) {
        acc += (1.0 - acc.a) * ground;
        crossed = 1.0;
        samples += march(d, cut, tExit, (tExit - cut) / full, acc);
    }
#endif
    outColor = acc;
    // y: the surface was composited into this ray (the present pass must not add it again).
    outStats = vec4(float(samples), crossed, 0.0, 1.0);
}
