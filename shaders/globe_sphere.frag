#version 450 core
// Pass 1, plain globe: ray-trace the sphere per pixel and write the G-buffer (the graticule is
// an overlay, drawn after it). DEPTH: also the exact depth, for the overlays that test against it.
#include "common_camera.glsl"
#include "common_sphere.glsl"
#include "common_field.glsl"

uniform vec3 uLightDir;
uniform int uFlat;        // the comparison scene: one unlit colour
uniform vec3 uFlatColor;

layout(location = 0) out vec4 outColor;
layout(location = 1) out vec4 outPosition;

void main() {
    vec3 d = cameraRayDirection(gl_FragCoord.xy);
    float t = intersectEarth(d);
    if (t <= 0.0) discard;
    vec3 p = t * d;
    vec3 n = normalize(p - uEarthCenter);

    // A procedural ocean-and-land-agnostic base colour: the plain globe has no imagery.
    vec3 base = vec3(0.045, 0.09, 0.19);
    float diffuse = max(dot(n, uLightDir), 0.0);
    vec3 color = uFlat != 0 ? uFlatColor : base * (0.35 + 0.65 * diffuse);
    // A 2D field over it, unlit: its colours are the legend's.
    vec4 field = fieldColour(degrees(atan(n.y, n.x)), degrees(asin(clamp(n.z, -1.0, 1.0))));
    color = mix(color, field.rgb, field.a);

    outColor = vec4(color, 1.0);
    outPosition = vec4(p, 1.0);
#ifdef DEPTH
    gl_FragDepth = reversedDepth(p);
#endif
}
