// A 2D field draped over the ground (globe::FieldLayer): the sampling rule of
// engine/data/include/atmoglobe/data/surface_grid.hpp. The values texture holds
// (value × valid, valid), so that its bilinear filter and mipmaps average over the valid nodes;
// a point is missing where they weigh less than half. Colours follow the interpolated value.
#include "common_bindings.glsl"

layout(binding = ATMO_FIELD_VALUES) uniform sampler2D uFieldValues;
layout(binding = ATMO_FIELD_VALUES_NEXT) uniform sampler2D uFieldValuesNext;
layout(binding = ATMO_FIELD_LON) uniform sampler1D uFieldLonTable;  // texelFetch only
layout(binding = ATMO_FIELD_LAT) uniform sampler1D uFieldLatTable;
layout(binding = ATMO_FIELD_COLOURS) uniform sampler1D uFieldColours;  // linear
uniform int uField;          // 0: no field
uniform vec4 uFieldLon;      // first node, span to the last node, first cell, last cell (degrees)
uniform vec4 uFieldLat;
uniform vec2 uFieldNodes;    // nx, ny
uniform int uFieldWraps;     // the longitudes go round the globe
uniform vec2 uFieldRange;    // the colours' min and max
uniform float uFieldOpacity;
uniform float uFieldBlend;   // between the two steps
uniform int uFieldRotated;   // 1: the grid's axes are about a rotated pole (SurfaceGrid::rotation)
uniform mat3 uFieldGridFromEarth;  // Earth-centred axes → the grid's

// A table read at x in 0…1 (entries at i / (size − 1)), interpolated in full precision.
vec4 fieldTable(sampler1D table, float x) {
    int n = textureSize(table, 0);
    float p = clamp(x, 0.0, 1.0) * float(n - 1);
    int i = min(int(p), n - 2);
    return mix(texelFetch(table, i, 0), texelFetch(table, i + 1, 0), p - float(i));
}

// The fractional node index d degrees past an open axis' first node (its uniform `axis`),
// extended by the end cells beyond the ends.
float fieldIndexOpen(sampler1D table, vec4 axis, float nodes, float d) {
    if (d < 0.0) return d / axis.z;
    if (d > axis.y) return nodes - 1.0 + (d - axis.y) / axis.w;
    return fieldTable(table, d / axis.y).r * (nodes - 1.0);
}

// The field's colour (linear RGB) and opacity at a point; alpha 0 where there is none.
vec4 fieldColour(float lonDeg, float latDeg) {
    if (uField == 0) return vec4(0.0);
    if (uFieldRotated != 0) {
        // Into the grid's longitude and latitude (float: ~1e-7 rad, under a metre).
        const float toRad = 0.0174532925199433;
        float cl = cos(latDeg * toRad);
        vec3 g = uFieldGridFromEarth * vec3(cl * cos(lonDeg * toRad), cl * sin(lonDeg * toRad), sin(latDeg * toRad));
        lonDeg = atan(g.y, g.x) / toRad;
        latDeg = atan(g.z, length(g.xy)) / toRad;
    }
    float d = mod(lonDeg - uFieldLon.x, 360.0);
    vec2 fi;
    if (uFieldWraps != 0) {
        fi.x = fieldTable(uFieldLonTable, d / 360.0).r * uFieldNodes.x;
    } else {
        if (d > uFieldLon.y && d - uFieldLon.y > 360.0 - d) d -= 360.0;
        fi.x = fieldIndexOpen(uFieldLonTable, uFieldLon, uFieldNodes.x, d);
    }
    fi.y = fieldIndexOpen(uFieldLatTable, uFieldLat, uFieldNodes.y, latDeg - uFieldLat.x);
    vec2 uv = (fi + 0.5) / uFieldNodes;
    // The mip level from the unwrapped coordinate: across a wrapping grid's seam uv.x jumps by 1.
    vec2 gx = dFdx(uv), gy = dFdy(uv);
    if (uFieldWraps != 0) {
        gx.x -= round(gx.x);
        gy.x -= round(gy.x);
    }
    vec2 a = textureGrad(uFieldValues, uv, gx, gy).rg;
    vec2 b = textureGrad(uFieldValuesNext, uv, gx, gy).rg;
    bool inside = fi.y >= -0.5 && fi.y <= uFieldNodes.y - 0.5 &&
                  (uFieldWraps != 0 || (fi.x >= -0.5 && fi.x <= uFieldNodes.x - 0.5));
    // The nearer step decides whether there is a value; both valid: blended.
    vec2 nearer = uFieldBlend < 0.5 ? a : b, other = uFieldBlend < 0.5 ? b : a;
    if (!inside || nearer.y < 0.5) return vec4(0.0);
    float v = nearer.x / nearer.y;
    if (other.y >= 0.5) v = mix(a.x / a.y, b.x / b.y, uFieldBlend);
    float x = (v - uFieldRange.x) / (uFieldRange.y - uFieldRange.x);
    // Clamped to the ends; the linear, texel-centred lookup is TransferFunction::evaluate's.
    return vec4(texture(uFieldColours, clamp(x, 0.0, 1.0)).rgb, uFieldOpacity);
}
