// The adaptive march's steps: the ray clipped to the shells, the front, and where one step
// from it may go (volume_raycast.frag). Uses geometry.glsl.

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
    f.index = indexAt(f.pt);
    f.layer = clamp(int(floor(f.index.z)), 0, lastLayer);
    f.inside = insideWalls(f.pt.uvs);
    f.value = f.inside ? classifyIndex(f.index) : vec2(0.0);
    return f;
}

#ifdef COLUMNS
// With column levels, where a visible step from f to e first crosses a level (the index's
// level, nearly linear across a step: by the secant) e is put there, on the level; returns
// e's layer (the one below a level crossed going down).
int columnCrossing(Front f, Ray ray, inout StepEnd e, int lastLayer) {
    float k0 = f.index.z, k1 = e.index.z;
    bool rising = k1 > k0;
    float level = rising ? floor(k0 + 1e-3) + 1.0 : ceil(k0 - 1e-3) - 1.0;
    bool crosses = (rising ? k1 > level + 1e-3 : k1 < level - 1e-3) && level >= 0.0 &&
                   level <= uCells.z;
    if (crosses) {
        // One secant, the point put there on the level: its (x, y) located, its layer the one
        // it enters (two levels' heights, not a search). Measured on the Katrina nest at k = 20,
        // median GPU ms of six views and covered RMSE (docs/BENCHMARKS.md, "Session 29"): this
        // 134 ms, 1.27; the secant then a search there 189, 1.35; two rounds of regula falsi
        // with the search 232, 1.24; no stop on the levels 104, 2.05 (worst view 6.9).
        e.t = mix(f.t, e.t, (level - k0) / (k1 - k0));
        e.pt = locate((ray.tEnter + e.t) * ray.d);
        e.index = horizontalIndex(e.pt.uvs);
        e.index.z = level;
        int below = clamp(int(level) - (rising ? 0 : 1), 0, int(uCells.z) - 1);
        e.pt.layer = levelHeight(e.index.xy, below + 1) - levelHeight(e.index.xy, below);
    }
    return clamp(int(floor(e.index.z)) - (crosses && !rising ? 1 : 0), 0, lastLayer);
}

#ifdef SKIPPING
// A jump from f through the run of invisible layers holding its layer (levels nearest.x + 1
// to nearest.y, volume::PreparedVolume::layerMasks in its brick column): it may go as far as
// its height stays above the highest any column puts the run's first level and below the
// lowest any puts its last (uLevelSpans), so that wherever it is it lies in the run. False
// where f's own height is outside that (a valley's column beside a ridge's): a step instead.
bool columnJump(Front f, Ray ray, uvec2 nearest, bool down, float tEnd, out float tJump) {
    float floorH = nearest.x == 0xFFFFu ? -3.0e38 : texelFetch(uLevelSpans, int(nearest.x) + 1, 0).g;
    float ceilH = nearest.y == 0xFFFFu ? 3.0e38 : texelFetch(uLevelSpans, int(nearest.y), 0).r;
    float h = uBottom + f.pt.uvs.z * (uTop - uBottom);
    tJump = tEnd;
    // Not from where a jump just ended (its height rounds either way of the bound, and jumps
    // of nothing would run the march out of steps): a step on from there.
    float margin = 1e-5 * (uTop - uBottom);
    if (h < floorH + margin || h > ceilH - margin) return false;
    float lo, hi;
    if (down) {
        // Down to the floor's sphere, or where it turns up (its closest approach) if it never
        // reaches it. A root behind the front says the front is already at or below the floor
        // (its located height and the root round differently: at a grazing limb a few
        // centimetres of height are kilometres of ray): a step, not a jump on to the turn,
        // which would pass the visible layers below unseen.
        tJump = -ray.bq;
        if (floorH > -1e38 && roots(ray.bq, ray.q2 + sphereC(floorH), lo, hi))
            tJump = lo > f.t ? lo : f.t;
    } else if (ceilH < 1e38 && roots(ray.bq, ray.q2 + sphereC(ceilH), lo, hi)) {
        tJump = hi;
    }
    if (tJump > f.t) return true;
    tJump = tEnd;  // (a step instead: unbounded by the jump)
    return false;
}
#endif
#endif

// Where one step from `f` may go: in a layer that may hold something visible, to the next
// level (down through the layer's bottom before the ray's closest approach to the centre, up
// through its top after), no farther than the next cell face sideways (the data's
// interpolation kinks there too) and at most uStepVoxels cells sideways. In one that holds
// nothing within a brick sideways (`visible` false), on to the next layer that may, or as far
// as the ray stays within that brick: that segment adds nothing.
StepEnd stepFrom(Front f, Ray ray, float tEnd, vec2 brickTurn, int lastLayer, out bool visible) {
    vec3 d = ray.d;
    bool down = f.t < -ray.bq;
#ifdef COLUMNS
    vec3 cell = axisCellSize(f.pt.uvs) * metresPerUnit(f.pt);
    cell.z = f.pt.layer * uExaggeration;  // the layer indexAt() found (cellSize would seek it)
#else
    vec3 cell = cellSize(f.pt.uvs) * metresPerUnit(f.pt);
#endif
#ifdef PAGED
    cell.xy *= pagedSpacing(f.index);  // the cells of the level drawn here
#endif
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
    float visibleCap = cap;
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
#ifdef COLUMNS
    // The levels are no spheres: a visible step is bounded vertically by its layer and then
    // put on the first level it crosses (columnCrossing); a jump goes as far as its height
    // stays within the invisible layers' span over every column (columnJump), or is a step.
    float tJump = tEnd;
#ifdef SKIPPING
    if (!visible) visible = !columnJump(f, ray, nearest, down, tEnd, tJump);
    if (visible) cap = visibleCap;  // (a jump refused: a step)
#endif
    if (visible) cap = min(cap, uStepVoxels * cell.z / max(upward, 1e-6));
    level = -1;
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
#ifdef COLUMNS
    tLevel = min(tLevel, tJump);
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
    e.index = indexAt(e.pt);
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
#ifdef COLUMNS
    e.layer = visible ? columnCrossing(f, ray, e, lastLayer)
                      : clamp(int(floor(e.index.z)), 0, lastLayer);
#endif
    e.inside = insideWalls(e.pt.uvs);
    e.voxels = visible ? length(indexDelta(f.index, e.index)) : 0.0;
    return e;
}
