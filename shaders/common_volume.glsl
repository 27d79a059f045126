// The spherical mapping (the paper's Eq. 2 and Eq. 3, in stable form) from a camera-relative
// point to normalised volume coordinates (u, v, s), and the length of one voxel along a ray.
//
// Altitude is the delicate part: |p + camera| − R in float loses ~0.5 m at Earth scale. So the
// point is taken into a local frame at the mesh origin O (east, north, up; O at radius r0) and
//   ρ² − R² = |q|² + 2 q_z r0 + (r0² − R²),   h·k = (ρ² − R²) / (ρ + R),
// where r0² − R² comes from the CPU in double: no term cancels.
//
// The ray caster's per-frame values are one uniform block, filled by volume::RayCaster from its
// C++ twin VolumeBlockData (engine/volume/src/volume_block.hpp), member for member (std140).
#include "common_bindings.glsl"
#include "common_validity.glsl"

layout(std140, binding = ATMO_BLOCK_VOLUME) uniform VolumeBlock {
    mat3 uToLocal;          // scene axes → local east/north/up at O
    vec3 uOriginRel;        // O − camera
    float uOriginRadius;    // r0, metres
    vec3 uCells;            // cells per axis: (nx − 1 or nx when wrapping, ny − 1, nz − 1)
    float uOriginC;         // r0² − R², metres²
    vec3 uMinCell;          // smallest cell per axis, normalised units
    float uRadius;          // R
    vec3 uTexSize;          // texels per axis of the volume texture
    float uExaggeration;    // vertical exaggeration k: heights drawn at R + h·k
    ivec3 uNonUniform;      // per axis: 1 where it is sampled through its lookup texture
    int uGlobal;            // 1: longitude wraps
    vec2 uShellC;           // r0² − (R + bottom·k)², r0² − (R + top·k)², from double
    vec2 uColumnCount;      // brick columns across and along the grid
    float uWest;            // radians
    float uWidth;           // radians (2π for a global extent)
    float uSouth;           // radians
    float uHeight;          // radians
    float uBottom;          // metres (true altitude)
    float uTop;             // metres
    float uLookupSize;      // texels of each lookup texture
    float uOriginLift;      // r0 − R, metres
    float uStepVoxels;      // adaptive: the most cells a step crosses sideways
    float uTfMin;           // the transfer function's value range
    float uTfMax;
    float uNormMin;         // R8: value = uNormMin + stored · uNormRange
    float uNormRange;
    float uTimeFraction;    // weight of the next time step
    float uSurfaceAlpha;    // opacity of the G-buffer surface (TRANSLUCENT)
    int uInside;            // camera inside the volume: rays start at the camera
    int uSamples;           // paper: samples per ray
    int uEarlyStop;         // 1: stop a ray once it is opaque
    int uNormalized;        // 1: R8 storage, see uNormMin
    vec4 uIso[4];           // ISO: x = the iso value, data units
    vec4 uIsoColor[4];      // ISO: linear RGB, opacity
    int uIsoCount;          // ISO: surfaces in use
    int uShowVolume;        // ISO: 0 = the surfaces alone, no transfer function
    vec2 uReserved;         // (unused: the G-buffer's pixel is common_camera.glsl's fullResolutionPixel)
    vec4 uOriginAngles;     // the mesh origin's normalised (u, v), and sin φ0, cos φ0
    vec4 uValidityLo[2];     // per step (current, next): where its validity box must be read,
    vec4 uValidityHi[2];     // [lo, hi] in grid index; lo.w = 1 where it has one (0: all valid)
    vec4 uValidityOrigin[2]; // per step: the box's first grid point
    vec4 uValidityScale[2];  // per step: 1 / the box's points per axis
    // PAGED (volume/bricks.hpp): per level its spacing in the file's cells (xy) and bricks
    // (zw); level l's first page-atlas row in uPageRows[l / 4][l % 4]; 1 / the pool's texels
    // (xyz) and slots across (w); the coarsest level (x), the pool has a validity texture (y).
    vec4 uPageLevels[16];
    vec4 uPageRows[4];
    vec4 uPoolScale;
    ivec4 uPaging;
    // Scene (Earth-centred) axes → the grid's (a rotated pole's; the identity otherwise): every
    // point and direction is taken into them before locate(), which works in the grid's axes.
    mat3 uGridFromScene;
    // LATTICE (geo/lattice.hpp): the cone (x: n, y: K, the plane radius at colatitude χ being
    // K·tan(χ/2)^n, z: the hemisphere's sign h, w: 1 for polar stereographic, n = 1); the
    // plane's first node and 1 / the span to its last (x0, y0, 1/(x1 − x0), 1/(y1 − y0));
    // (cos, sin) of the standard longitude and 1 / (m_max·R), m_max the largest map scale on
    // the lattice and R the projection's sphere.
    vec4 uLatticeCone;
    vec4 uLatticePlane;
    vec4 uLatticeTurn;
};

// Non-uniform axes: normalised coordinate → (fractional index / cells, cell size), sampled at
// uLookupSize points x_i = i / (uLookupSize − 1). Uniform axes use uvs · cells directly.
layout(binding = ATMO_RAYCAST_AXIS_LOOKUP_X) uniform sampler1D uAxisLookupX;
layout(binding = ATMO_RAYCAST_AXIS_LOOKUP_X + 1) uniform sampler1D uAxisLookupY;
layout(binding = ATMO_RAYCAST_AXIS_LOOKUP_X + 2) uniform sampler1D uAxisLookupZ;

// The volume texture: the value per grid point, and the next time step's. Each step's validity
// (1 valid, 0 missing) is stored over its validity box only (volume::PreparedVolume): outside
// the box every voxel is valid.
layout(binding = ATMO_RAYCAST_VOLUME) uniform sampler3D uVolume;
layout(binding = ATMO_RAYCAST_VOLUME_NEXT) uniform sampler3D uVolumeNext;  // blended by uTimeFraction
layout(binding = ATMO_RAYCAST_VALIDITY) uniform sampler3D uValidity;
layout(binding = ATMO_RAYCAST_VALIDITY_NEXT) uniform sampler3D uValidityNext;

// Where step s's validity must be read at grid index `index` (common_validity.glsl).
bool inValidityBox(int s, vec3 index) {
    return inValidityWindow(index, uValidityLo[s], uValidityHi[s]);
}

// Step s's interpolated validity at grid index `index` (trilinear as the values are).
float validityAt(int s, vec3 index) {
    if (!inValidityBox(s, index)) return 1.0;
    vec3 tc = validityCoordinate(index, uValidityOrigin[s], uValidityScale[s]);
    return s == 0 ? textureLod(uValidity, tc, 0.0).r : textureLod(uValidityNext, tc, 0.0).r;
}

const float TWO_PI = 6.28318530717959;

struct VolumePoint {
    vec3 uvs;          // normalised coordinates; inside the data when all in [0, 1]
    vec3 up, east, north;
    float rho;         // scene radius, metres
    float cosLat;      // cos(latitude), from the point's distance to the axis
    float scale;       // LATTICE: plane metres per scene metre here (the map scale at ρ)
    float layer;       // COLUMNS: the height of the layer holding it, metres (indexAt)
};

// A camera-relative point or a direction of the scene in the grid's axes (locate's input).
vec3 toGrid(vec3 v) {
    return uGridFromScene * v;
}

#ifdef LATTICE
// A point's normalised (u, v) on a cone's lattice (geo/lattice.hpp), and the lattice's axes on
// the ground there in place of east and north (with the map scale, what metresPerUnit and the
// march's faces need). From w, the point from the Earth's centre, with no angle of Earth size:
// tan(χ/2) = |w.xy| / (ρ + h·w.z) (χ the colatitude from the cone's pole), the plane radius
// K·tan(χ/2)^n, the angle n·Δλ, Δλ from w turned to the standard longitude. Polar
// stereographic (n = 1) is rational in w. Float error: ~1 m on a plane of 10⁷ m
// (docs/RENDERING.md, "Grids on a projection's lattice").
void latticeLocate(vec3 w, float rho, float horizontal, inout VolumePoint o) {
    float h = uLatticeCone.z;
    vec2 turned = vec2(uLatticeTurn.x * w.x + uLatticeTurn.y * w.y,
                       uLatticeTurn.x * w.y - uLatticeTurn.y * w.x);
    float denom = rho + h * w.z;
    vec2 plane, sc;  // sc: sin, cos of the meridians' convergence a
    if (uLatticeCone.w != 0.0) {
        float k = uLatticeCone.y / denom;
        plane = vec2(k * turned.y, -h * k * turned.x);
        o.scale = k;
        sc = horizontal > 0.0 ? vec2(turned.y, turned.x) / horizontal : vec2(0.0, 1.0);
    } else {
        float n = uLatticeCone.x;
        float rm = uLatticeCone.y * exp2(n * log2(max(horizontal / denom, 1e-30)));
        float a = n * atan(turned.y, turned.x);
        sc = vec2(sin(a), cos(a));
        plane = rm * vec2(sc.x, -h * sc.y);
        o.scale = n * rm / max(horizontal, 1e-30);
    }
    o.uvs.xy = (plane - uLatticePlane.xy) * uLatticePlane.zw;
    vec3 east = o.east, north = o.north;
    o.east = sc.y * east - h * sc.x * north;   // the lattice's +x on the ground
    o.north = h * sc.x * east + sc.y * north;  // and its +y
}
#endif

// p: camera-relative, in the grid's axes (toGrid); so are the point's up, east and north.
VolumePoint locate(vec3 p) {
    VolumePoint o;
    vec3 q = uToLocal * (p - uOriginRel);
    float rho2mR2 = dot(q, q) + 2.0 * q.z * uOriginRadius + uOriginC;
    vec3 fromCentreLocal = vec3(q.xy, q.z + uOriginRadius);
    float rho = length(fromCentreLocal);
    float hk = rho2mR2 / (rho + uRadius);
    vec3 w = transpose(uToLocal) * fromCentreLocal;  // scene axes, from the Earth's centre
    float horizontal = length(w.xy);
    float s = (hk / uExaggeration - uBottom) / (uTop - uBottom);
#ifdef LATTICE
    o.uvs = vec3(0.0, 0.0, s);  // (u, v) from the lattice below
#else
    // Longitude and latitude as small angles from the origin's (lon0, lat0), each the atan of
    // two terms without cancellation: atan's error is relative, so a small angle keeps it
    // small in absolute terms, where the point's own angle would carry ~1e-6 rad of a
    // polynomial atan (measured on llvmpipe: 0.01 of a 0.015° cell; docs/RENDERING.md,
    // "Numerical stability"). With (a, b, c) = fromCentreLocal (east, north, up at O):
    //   λ − λ0 = atan(a, m),  m = c·cos φ0 − b·sin φ0 (the part along O's meridian plane),
    //   φ − φ0 = atan(b − sin φ0·a²/(h + m), h·cos φ0 + z·sin φ0),  h = |w.xy|, z = w.z,
    // since sin(φ − φ0)·ρ = z·cos φ0 − h·sin φ0 = b − sin φ0·(h − m).
    float s0 = uOriginAngles.z, c0 = uOriginAngles.w;
    float m = fromCentreLocal.z * c0 - q.y * s0;
    float dLon = atan(q.x, m);
    // a²/(h + m) = h − m (h² = a² + m²): the form that does not cancel for m's sign.
    float bend = m >= 0.0 ? q.x * q.x / max(horizontal + m, 1e-30) : horizontal - m;
    float dLat = atan(q.y - s0 * bend, horizontal * c0 + w.z * s0);
    float u = uOriginAngles.x + dLon / uWidth;
    float period = TWO_PI / uWidth;
    u = mod(u, period);
    if (uGlobal == 0 && u > 1.0 + 0.5 * (period - 1.0)) u -= period;
    o.uvs = vec3(u, uOriginAngles.y + dLat / uHeight, s);
#endif
    o.up = w / rho;
    o.east = horizontal > 0.0 ? vec3(-w.y, w.x, 0.0) / horizontal : vec3(0.0, 1.0, 0.0);
    o.north = cross(o.up, o.east);
    o.rho = rho;
    o.cosLat = horizontal / rho;
    o.scale = 1.0;
    o.layer = 0.0;
#ifdef LATTICE
    latticeLocate(w, rho, horizontal, o);
#endif
    return o;
}

#ifdef COLUMNS
// Levels in their columns (data::Dataset::columnLevels(): WRF's terrain-following levels as
// the model wrote them). Each step's node heights are a texture of the values' size; a level's
// height at a point is their bilinear at its (x, y), weighed in float (a texture unit's filter
// holds its weights to 8 bits: over a ridge whose columns differ by 3 km that is 12 m, most of
// a thin layer), blended in time as the values are; the point's level is where its column's
// heights pass its own, linear in height between levels: the reference's rule
// (engine/reference/src/reference_renderer.cpp). Found by bisection, its first two probes at
// the level the point's share of its column's span guesses (uLevelShares) and the one next to
// it: four levels where the guess holds, one more per halving where it does not.
layout(binding = ATMO_RAYCAST_HEIGHTS) uniform sampler3D uHeights;
layout(binding = ATMO_RAYCAST_HEIGHTS_NEXT) uniform sampler3D uHeightsNext;
layout(binding = ATMO_RAYCAST_LEVEL_SPANS) uniform sampler1D uLevelSpans;    // lowest, highest (texelFetch)
layout(binding = ATMO_RAYCAST_LEVEL_SHARES) uniform sampler1D uLevelShares;  // share → level / cells

// Level k's height (metres) at the fractional column (x, y).
// (A wrapping longitude's last cell joins its last column to its first.)
float levelHeight(vec2 xy, int k) {
    ivec2 size = ivec2(uTexSize.xy);
    vec2 c = clamp(xy, vec2(0.0), vec2(size - 1));
    ivec2 i0 = min(ivec2(floor(c)), size - 2);
    if (uGlobal != 0) {
        c.x = mod(xy.x, float(size.x));
        i0.x = min(int(floor(c.x)), size.x - 1);
    }
    vec2 w = c - vec2(i0);
    int x1 = uGlobal != 0 ? (i0.x + 1) % size.x : i0.x + 1;
    ivec3 a = ivec3(i0, k), b = ivec3(x1, i0.y, k), up = ivec3(0, 1, 0);
    vec4 h = vec4(texelFetch(uHeights, a, 0).r, texelFetch(uHeights, b, 0).r,
                  texelFetch(uHeights, a + up, 0).r, texelFetch(uHeights, b + up, 0).r);
#ifdef TIME_BLEND
    vec4 n = vec4(texelFetch(uHeightsNext, a, 0).r, texelFetch(uHeightsNext, b, 0).r,
                  texelFetch(uHeightsNext, a + up, 0).r, texelFetch(uHeightsNext, b + up, 0).r);
    h = mix(h, n, uTimeFraction);
#endif
    return mix(mix(h.x, h.y, w.x), mix(h.z, h.w, w.x), w.y);
}

// The fractional level at height h in the column at (x, y), and its layer's height (metres).
// Beyond the first and last levels the end layers go on (below 0, above the cells: no data
// there, columnEdge()), so that the march's linear validity finds the column's ends.
float columnLevel(vec2 xy, float h, out float layer) {
    int n = int(uCells.z);
    float lo = levelHeight(xy, 0), hi = levelHeight(xy, n);
    if (h <= lo) {
        layer = levelHeight(xy, 1) - lo;
        return (h - lo) / layer;
    }
    if (h >= hi) {
        layer = hi - levelHeight(xy, n - 1);
        return float(n) + (h - hi) / layer;
    }
    float share = (h - lo) / (hi - lo);
    float size = float(textureSize(uLevelShares, 0));
    float guessed = textureLod(uLevelShares, (share * (size - 1.0) + 0.5) / size, 0.0).r;
    int guess = clamp(int(guessed * float(n)), 0, n - 1);
    int a = 0, b = n;
    float ha = lo, hb = hi;
    for (int i = 0; i < 18 && b - a > 1; ++i) {
        int m = i == 0 ? guess : (i == 1 ? (a == guess ? guess + 1 : guess - 1) : (a + b) / 2);
        if (m <= a || m >= b) m = (a + b) / 2;
        float hm = levelHeight(xy, m);
        if (hm <= h) {
            a = m;
            ha = hm;
        } else {
            b = m;
            hb = hm;
        }
    }
    layer = hb - ha;
    return float(a) + (h - ha) / layer;
}

// The height (metres) of fractional level k in the column at (x, y), linear between levels.
float columnHeight(vec2 xy, float k) {
    int k0 = clamp(int(floor(k)), 0, int(uCells.z) - 1);
    return mix(levelHeight(xy, k0), levelHeight(xy, k0 + 1), k - float(k0));
}

// How valid the column's ends let a point at fractional level k be: ½ on the first and the
// last level, rising to 1 a layer inside and falling to 0 a layer outside, so that a step's
// linear validity crosses ½ where the step crosses the column's end (raycast/segment.glsl).
float columnEdge(float k) {
    return clamp(0.5 + 0.5 * min(k, uCells.z - k), 0.0, 1.0);
}
#endif

vec2 axisLookup(sampler1D map, float x) {
    return textureLod(map, (clamp(x, 0.0, 1.0) * (uLookupSize - 1.0) + 0.5) / uLookupSize, 0.0).rg;
}

// Fractional grid index of normalised coordinates. Programs for grids with a non-uniform axis
// are built with NON_UNIFORM; the others never look an axis up.
// The fractional grid index, but with COLUMNS the vertical's as its axis has it (not sought).
vec3 horizontalIndex(vec3 uvs) {
    vec3 index = uvs * uCells;
#ifdef NON_UNIFORM
    if (uNonUniform.x != 0) index.x = axisLookup(uAxisLookupX, uvs.x).r * uCells.x;
    if (uNonUniform.y != 0) index.y = axisLookup(uAxisLookupY, uvs.y).r * uCells.y;
    if (uNonUniform.z != 0) index.z = axisLookup(uAxisLookupZ, uvs.z).r * uCells.z;
#endif
    return index;
}

// With COLUMNS the level is the column's (columnLevel), and `layer` its layer's height.
vec3 gridIndexLayer(vec3 uvs, out float layer) {
    vec3 index = horizontalIndex(uvs);
    layer = 0.0;
#ifdef COLUMNS
    index.z = columnLevel(index.xy, uBottom + uvs.z * (uTop - uBottom), layer);
#endif
    return index;
}

vec3 gridIndex(vec3 uvs) {
    float layer;
    return gridIndexLayer(uvs, layer);
}

// The value at a fractional grid index, in data units (the R8 format's stored fraction
// mapped back), and its interpolated validity (valid where ≥ 0.5): the hardware's trilinear
// filter, the next step blended in with TIME_BLEND. The blend weighs each step by its validity
// there, so where one step has no data (a moving nest's steps cover different ground) the
// other's value shows, never a mix with a fill; where both are valid it is the plain mix.
#ifdef TIME_BLEND
vec2 blendSteps(vec2 current, vec2 next) {
    float wa = current.g * (1.0 - uTimeFraction), wb = next.g * uTimeFraction;
    float g = wa + wb;
    return vec2(g > 0.0 ? (current.r * wa + next.r * wb) / g : current.r, g);
}
#endif

// Where a grid index reads the texture, and the validity there: with COLUMNS a level beyond
// the column's ends reads the end's value, its validity falling with columnEdge().
vec3 storedIndex(vec3 at) {
#ifdef COLUMNS
    return vec3(at.xy, clamp(at.z, 0.0, uCells.z));
#else
    return at;
#endif
}

float columnValidity(float validity, vec3 at) {
#ifdef COLUMNS
    return min(validity, columnEdge(at.z));
#else
    return validity;
#endif
}

// A stored texel's value in data units: the R8 format's fraction mapped back (the float
// formats store data units).
float decodeStored(float stored) {
    return uNormalized != 0 ? uNormMin + stored * uNormRange : stored;
}

#ifdef PAGED
// A paged volume (volume/bricks.hpp): the pool of bricks at uVolume (and its validity at
// uValidity), found through step s's page atlas. The level map's entry at the point's level-0
// brick names the level the view chose there; that level's slot table, the slot of the brick
// holding the point (0: not resident, and the next coarser level is tried; the coarsest is
// always resident). Within a brick the point's index at the level is the file's index over the
// level's spacing, less the brick's first cell: the hardware's trilinear filter then reads only
// the brick's own points (it shares its edge points with the next brick).
layout(binding = ATMO_RAYCAST_PAGES) uniform usampler2D uPages;
layout(binding = ATMO_RAYCAST_PAGES_NEXT) uniform usampler2D uPagesNext;
const float PAGE_CELLS = float(ATMO_PAGE_CELLS);

uint pageEntry(int s, ivec2 at) {
    return s == 0 ? texelFetch(uPages, at, 0).r : texelFetch(uPagesNext, at, 0).r;
}

vec3 pagedCoordinate(int s, vec3 index) {
    ivec2 fine = ivec2(clamp(floor(index.xy / PAGE_CELLS), vec2(0.0), uPageLevels[0].zw - 1.0));
    int coarsest = uPaging.x;
    for (int l = int(pageEntry(s, fine)); l <= coarsest; ++l) {
        vec4 level = uPageLevels[l];
        vec2 at = index.xy / level.xy;
        vec2 brick = clamp(floor(at / PAGE_CELLS), vec2(0.0), level.zw - 1.0);
        uint entry = pageEntry(s, ivec2(brick) + ivec2(0, int(uPageRows[l >> 2][l & 3])));
        if (entry == 0u && l < coarsest) continue;
        int slot = max(int(entry) - 1, 0);
        int across = int(uPoolScale.w);
        vec2 origin = vec2(float(slot % across), float(slot / across)) * (PAGE_CELLS + 1.0);
        return vec3(origin + at - brick * PAGE_CELLS + 0.5, index.z + 0.5) * uPoolScale.xyz;
    }
    return vec3(0.0);
}

// The file's cells per cell of the level the view chose at the point (x, y): the march's
// steps and faces follow that level's cells (raycast/steps.glsl, raycast/geometry.glsl).
vec2 pagedSpacing(vec3 index) {
    ivec2 fine = ivec2(clamp(floor(index.xy / PAGE_CELLS), vec2(0.0), uPageLevels[0].zw - 1.0));
    return uPageLevels[int(pageEntry(0, fine))].xy;
}

vec2 pagedSample(int s, vec3 index) {
    vec3 tc = pagedCoordinate(s, index);
    float valid = uPaging.y != 0 ? textureLod(uValidity, tc, 0.0).r : 1.0;
    return vec2(textureLod(uVolume, tc, 0.0).r, valid);
}

vec2 storedValue(vec3 at) {
    vec3 index = storedIndex(at);
    vec2 sv = pagedSample(0, index);
#ifdef TIME_BLEND
    sv = blendSteps(sv, pagedSample(1, index));
#endif
    return vec2(decodeStored(sv.r), columnValidity(sv.g, at));
}
#else
vec2 storedValue(vec3 at) {
    vec3 index = storedIndex(at);
    vec3 tc = (index + 0.5) / uTexSize;
    vec2 sv = vec2(textureLod(uVolume, tc, 0.0).r, validityAt(0, index));
#ifdef TIME_BLEND
    sv = blendSteps(sv, vec2(textureLod(uVolumeNext, tc, 0.0).r, validityAt(1, index)));
#endif
    return vec2(decodeStored(sv.r), columnValidity(sv.g, at));
}
#endif

// Size of the cell holding the point, per axis, in normalised units.
// The axes' own cell sizes (with COLUMNS the vertical's is not the axis', see cellSize).
vec3 axisCellSize(vec3 uvs) {
    vec3 size = 1.0 / uCells;
#ifdef NON_UNIFORM
    if (uNonUniform.x != 0) size.x = axisLookup(uAxisLookupX, uvs.x).g;
    if (uNonUniform.y != 0) size.y = axisLookup(uAxisLookupY, uvs.y).g;
    if (uNonUniform.z != 0) size.z = axisLookup(uAxisLookupZ, uvs.z).g;
#endif
    return size;
}

// With COLUMNS the point's layer is sought in its column (four levels or more): callers that
// know it (the adaptive march, VolumePoint::layer) use it instead.
vec3 cellSize(vec3 uvs) {
    vec3 size = axisCellSize(uvs);
#ifdef COLUMNS
    float layer;
    gridIndexLayer(vec3(uvs.xy, clamp(uvs.z, 0.0, 1.0)), layer);
    size.z = layer / (uTop - uBottom);
#endif
    return size;
}

// Normalised units → scene metres at a point (east, north, up).
vec3 metresPerUnit(VolumePoint pt) {
#ifdef LATTICE
    return vec3(1.0 / (uLatticePlane.zw * pt.scale), (uTop - uBottom) * uExaggeration);
#endif
    float cosLat = max(pt.cosLat, 1e-4);
    return vec3(uWidth * pt.rho * cosLat, uHeight * pt.rho, (uTop - uBottom) * uExaggeration);
}

bool insideVolume(vec3 uvs) {
    return all(greaterThanEqual(uvs, vec3(0.0))) && all(lessThanEqual(uvs, vec3(1.0)));
}

// Physical size of the voxel (east, north, up) at a point, in scene metres.
vec3 voxelSize(VolumePoint pt) {
    return cellSize(pt.uvs) * metresPerUnit(pt);
}

// Length of ray, direction d, that crosses one voxel: 1 / |d in voxel units|.
float voxelLengthAlong(VolumePoint pt, vec3 d) {
    vec3 local = vec3(dot(d, pt.east), dot(d, pt.north), dot(d, pt.up)) / voxelSize(pt);
    return 1.0 / max(length(local), 1e-30);
}
