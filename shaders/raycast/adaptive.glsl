// The adaptive march (volume_raycast.frag without PAPER): level to level and face to face,
// walls, validity edges and, with ISO, isosurfaces on every segment.
#include "segment.glsl"
#include "geometry.glsl"
#include "steps.glsl"

#ifdef ISO
#include "iso.glsl"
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
