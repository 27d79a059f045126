#version 450 core
// Each segment becomes a screen-space quad of the line's width plus an anti-aliasing fringe,
// clipped at the near plane first (a segment may pass behind the camera).
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;

in vec3 vRel[];
in vec3 vUp[];

#include "common_camera.glsl"

uniform float uHalfWidthPx;
uniform float uBiasPx;       // pulls the line towards the camera by this many pixels' worth

out vec3 gRel;
out vec3 gUp;
out float gAcrossPx;

vec4 biasedClip(vec3 rel, vec3 up, vec4 clip) {
    // Lines lie on the terrain; the tiles stand within the screen-space error of it. Moving the
    // end towards the camera along its own ray keeps it in place on screen and in front of the
    // surface it lies on, more so where the view grazes the surface.
    float dist = length(rel);
    float grazing = max(abs(dot(rel / dist, up)), 0.15);
    float pull = min(uBiasPx * uPixelAngle * dist / grazing, 0.5 * dist);
    float depthScale = dist / (dist - pull);  // clip z ∝ 1/depth in reversed-Z
    return vec4(clip.xy, clip.z * depthScale, clip.w);
}

void main() {
    vec4 a = gl_in[0].gl_Position, b = gl_in[1].gl_Position;
    vec3 ra = vRel[0], rb = vRel[1];
    vec3 ua = vUp[0], ub = vUp[1];
    float eps = uNear;
    if (a.w < eps && b.w < eps) return;
    if (a.w < eps) { float t = (eps - a.w) / (b.w - a.w); a = mix(a, b, t); ra = mix(ra, rb, t); }
    if (b.w < eps) { float t = (eps - b.w) / (a.w - b.w); b = mix(b, a, t); rb = mix(rb, ra, t); }
    a = biasedClip(ra, ua, a);
    b = biasedClip(rb, ub, b);
    vec2 sa = a.xy / a.w * 0.5 * uViewport, sb = b.xy / b.w * 0.5 * uViewport;
    vec2 d = sb - sa;
    float len = length(d);
    d = len > 1e-4 ? d / len : vec2(1.0, 0.0);
    vec2 n = vec2(-d.y, d.x);
    float w = uHalfWidthPx + 1.0;  // one pixel of fringe
    vec2 offs[4] = vec2[](-d * w + n * w, -d * w - n * w, d * w + n * w, d * w - n * w);
    float across[4] = float[](w, -w, w, -w);
    for (int i = 0; i < 4; ++i) {
        bool end = i >= 2;
        vec4 c = end ? b : a;
        c.xy += offs[i] / (0.5 * uViewport) * c.w;
        gl_Position = c;
        gRel = end ? rb : ra;
        gUp = end ? ub : ua;
        gAcrossPx = across[i];
        EmitVertex();
    }
    EndPrimitive();
}
