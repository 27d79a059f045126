#version 450 core
#include "common_bindings.glsl"
// Pass 1, terrain tiles: imagery (or a hypsometric ramp), lit with normals from the heightfield's
// slopes at the current exaggeration; writes colour and camera-relative position.
#include "common_globe.glsl"
#include "common_field.glsl"

in vec3 vRel;
in vec3 vUp;
in vec2 vUv;
in vec2 vSlope;
in float vRawHeight;

layout(binding = ATMO_TERRAIN_IMAGERY) uniform sampler2D uImagery;  // sRGB texture: sampled as linear colour
uniform int uHasImagery;
// The tile's own imagery, cut from a raster finer than uImagery (globe::ImageryTiles): 256²
// texels inside a one-texel apron, alpha 0 where the raster has no data. uTileRect: its
// north-west corner and size in vUv's coordinates.
layout(binding = ATMO_TERRAIN_TILE_IMAGERY) uniform sampler2D uTileImagery;
uniform int uHasTile;
uniform vec4 uTileRect;
uniform int uShade;       // 0: unlit (elevation only)
uniform vec3 uLightDir;   // unit, towards the light

layout(location = 0) out vec4 outColor;
layout(location = 1) out vec4 outPosition;

// The imagery at uv. Magnified (a texel wider than a pixel: close views, the default imagery's
// 20 km texels at 50 km range) it is interpolated here, bilinearly from texelFetch (sRGB decoded
// as by a sampler): llvmpipe's anisotropic filter (an elliptical weighted average) spreads each
// texel into a sharp-edged disc even at level 0, and close views were a mosaic of overlapping
// discs. Minified it is the anisotropic, mipmapped lookup that keeps oblique views sharp.
// wrap: longitude repeats (the global image); otherwise the edge texels clamp (a tile's apron).
vec4 sampleImagery(sampler2D tex, vec2 uv, bool wrap) {
    if (textureQueryLod(tex, uv).y > 0.0) return texture(tex, uv);
    ivec2 size = textureSize(tex, 0);
    vec2 p = uv * vec2(size) - 0.5;
    ivec2 i = ivec2(floor(p));
    vec2 f = p - vec2(i);
    // Latitude stops at the poles' rows.
    int x0 = wrap ? (i.x % size.x + size.x) % size.x : clamp(i.x, 0, size.x - 1);
    int x1 = wrap ? (x0 + 1) % size.x : clamp(i.x + 1, 0, size.x - 1);
    int y0 = clamp(i.y, 0, size.y - 1), y1 = clamp(i.y + 1, 0, size.y - 1);
    vec4 row0 = mix(texelFetch(tex, ivec2(x0, y0), 0), texelFetch(tex, ivec2(x1, y0), 0), f.x);
    vec4 row1 = mix(texelFetch(tex, ivec2(x0, y1), 0), texelFetch(tex, ivec2(x1, y1), 0), f.x);
    return mix(row0, row1, f.y);
}

vec3 imageryColor(vec2 uv) { return sampleImagery(uImagery, uv, true).rgb; }

// The ground's colour: the tile's imagery over the global image (or the hypsometric ramp).
vec3 groundColor() {
    vec3 base = uHasImagery != 0 ? imageryColor(vUv) : hypsometric(vRawHeight);
    if (uHasTile == 0) return base;
    vec2 t = (vUv - uTileRect.xy) / uTileRect.zw;
    vec4 tile = sampleImagery(uTileImagery, (1.0 + t * 256.0) / 258.0, false);
    return mix(base, tile.rgb, tile.a);
}

void main() {
    vec3 up = normalize(vUp);
    // East and north from up; at the poles any horizontal pair will do (the slope is zero).
    vec3 east = vec3(-up.y, up.x, 0.0);
    float el = length(east);
    east = el > 1e-6 ? east / el : vec3(0.0, 1.0, 0.0);
    vec3 north = cross(up, east);
    vec3 n = normalize(up - vSlope.x * east - vSlope.y * north);

    vec3 base = groundColor();
    float diffuse = max(dot(n, uLightDir), 0.0);
    // Hill shading: the cartographer's light from the north-west, 45° up, relative to flat
    // ground (flat land keeps its imagery's brightness; slopes facing the light brighten, those
    // away darken), so relief reads whatever the scene's light: from above the camera, the
    // default, it lights every gentle slope alike.
    vec3 hill = normalize(up + 0.70710678 * (north - east));
    float relief = clamp(max(dot(n, hill), 0.0) / dot(up, hill), 0.35, 1.65);
    vec3 color = uShade != 0 ? base * (0.25 + 0.75 * diffuse) * relief : base;
    // A 2D field over it, unlit: its colours are the legend's.
    vec4 field = fieldColour(vUv.x * 360.0 - 180.0, 90.0 - vUv.y * 180.0);
    color = mix(color, field.rgb, field.a);

    outColor = vec4(color, 1.0);
    outPosition = vec4(vRel, 1.0);
}
