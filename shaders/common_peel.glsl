// A peel pass of the translucent surfaces (frame::TranslucentLayers, docs/RENDERING.md
// "Translucent surfaces in depth order"): pass k keeps a fragment only in front of the opaque
// surfaces and behind the one pass k − 1 kept there; the depth test (Greater, reversed-Z) then
// keeps the nearest of what is left. A surface's depth is the same float computation in every
// pass, so the fragment one pass kept is the one the next drops, exactly.
#ifdef PEEL
// The opaque surfaces are the G-buffer's positions, as the ray caster reads them (the
// comparison scene's sphere writes no depth).
layout(binding = ATMO_PEEL_OPAQUE) uniform sampler2D uPeelOpaque;      // G-buffer position, w = 1 on surfaces
layout(binding = ATMO_PEEL_PREVIOUS) uniform sampler2D uPeelPrevious;  // pass k − 1's depth
uniform int uPeelLayer;  // k

// Whether this pass keeps a fragment at camera-relative point p of reversed-Z depth `depth`.
// While the camera moves the layers are peeled at the march's reduced resolution (the camera
// block's viewport): the opaque surface is then the G-buffer pixel holding this pixel's centre,
// the one the march reads (common_camera.glsl's fullResolutionPixel).
bool peelKeeps(vec3 p, float depth) {
    ivec2 px = ivec2(gl_FragCoord.xy);
    vec4 surface = texelFetch(uPeelOpaque, fullResolutionPixel(gl_FragCoord.xy, textureSize(uPeelOpaque, 0)), 0);
    if (surface.w != 0.0 && length(p) >= length(surface.xyz)) return false;  // behind a surface
    return uPeelLayer == 0 || depth < texelFetch(uPeelPrevious, px, 0).r;
}
#endif
