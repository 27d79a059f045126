#version 450 core
// Overlay lines into the G-buffer: colour blended by coverage (premultiplied), position and
// normal written as they are so the volume pass stops its rays at an opaque line.
in vec3 gRel;
in vec3 gUp;
in float gAcrossPx;

uniform vec3 uColor;      // linear RGB
uniform float uOpacity;
uniform float uHalfWidthPx;

layout(location = 0) out vec4 outColor;
layout(location = 1) out vec4 outPosition;

void main() {
    float coverage = clamp(uHalfWidthPx + 0.5 - abs(gAcrossPx), 0.0, 1.0);
    if (coverage <= 0.0) discard;
    float a = coverage * uOpacity;
    outColor = vec4(uColor * a, a);
    outPosition = vec4(gRel, 1.0);
}
