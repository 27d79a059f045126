#version 450 core
// Pass 1, plain globe: ray-trace the sphere per pixel and write the G-buffer.
#include "common_camera.glsl"
#include "common_sphere.glsl"

uniform int uGraticule;
uniform float uGraticuleSpacingDeg;
uniform float uGraticuleWidthPx;
uniform vec3 uLightDir;
uniform int uFlat;        // the comparison scene: one unlit colour
uniform vec3 uFlatColor;

layout(location = 0) out vec4 outColor;
layout(location = 1) out vec4 outPosition;
layout(location = 2) out vec4 outNormal;

const float PI = 3.14159265358979;

// Coverage of the nearest line of a family with the given spacing, anti-aliased over the
// coordinate's screen-space footprint. `deriv` is that footprint per pixel.
float lineCoverage(float coordDeg, float deriv) {
    float spacing = uGraticuleSpacingDeg;
    float dist = abs(coordDeg - spacing * round(coordDeg / spacing));
    float halfWidth = 0.5 * uGraticuleWidthPx * deriv;
    return 1.0 - smoothstep(halfWidth - 0.5 * deriv, halfWidth + 0.5 * deriv, dist);
}

void main() {
    vec3 d = cameraRayDirection(gl_FragCoord.xy);
    float t = intersectEarth(d);
    if (t <= 0.0) discard;
    vec3 p = t * d;
    vec3 n = normalize(p - uEarthCenter);

    // A procedural ocean-and-land-agnostic base colour: the plain globe has no data yet.
    vec3 base = vec3(0.045, 0.09, 0.19);
    float diffuse = max(dot(n, uLightDir), 0.0);
    vec3 color = uFlat != 0 ? uFlatColor : base * (0.35 + 0.65 * diffuse);

    if (uGraticule != 0 && uFlat == 0) {
        float latDeg = degrees(atan(n.z, length(n.xy)));
        float lonDeg = degrees(atan(n.y, n.x));
        // Longitude jumps at ±180°; a copy shifted by 180° is continuous there, so take the
        // smaller footprint of the two.
        float lonShifted = lonDeg < 0.0 ? lonDeg + 360.0 : lonDeg;
        float dLon = min(fwidth(lonDeg), fwidth(lonShifted));
        float dLat = fwidth(latDeg);
        float cover = lineCoverage(latDeg, dLat);
        // Meridians converge at the poles: fade them where they would merge into a blob.
        float meridianFade = smoothstep(88.0, 84.0, abs(latDeg));
        cover = max(cover, lineCoverage(lonDeg, dLon) * meridianFade);
        color = mix(color, vec3(0.55, 0.6, 0.65), 0.75 * cover);
    }

    outColor = vec4(color, 1.0);
    outPosition = vec4(p, 1.0);
    outNormal = vec4(n, 0.0);
    gl_FragDepth = reversedDepth(p);
}
