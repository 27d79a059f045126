#version 450 core
// Labels and marks, in window pixels (origin bottom-left). A mark whose anchor lies behind a
// surface in the G-buffer (a mountain, the globe's far side) is dropped here.
layout(location = 0) in vec2 aPixel;
layout(location = 1) in vec2 aUv;      // atlas texels for glyphs; −1…1 across a dot
layout(location = 2) in vec4 aColor;   // linear RGB, alpha
layout(location = 3) in vec3 aAnchor;  // camera-relative metres
layout(location = 4) in vec2 aAnchorPixel;
layout(location = 5) in float aKind;   // 0 glyph, 1 dot

#include "common_camera.glsl"

layout(binding = ATMO_LABELS_SURFACE) uniform sampler2D uSurface;  // G-buffer position
layout(binding = ATMO_LABELS_VOLUME) uniform sampler2D uVolume;  // the volume's premultiplied colour
uniform int uHasVolume;

out vec2 vUv;
out vec4 vColor;
flat out float vKind;

void main() {
    vec4 surface = texelFetch(uSurface, ivec2(aAnchorPixel), 0);
    float anchorDist = length(aAnchor);
    // A percent of the distance absorbs the terrain tiles' deviation from the true surface.
    bool hidden = surface.w > 0.5 && length(surface.xyz) < anchorDist * 0.99 - 20.0;
    vUv = aUv;
    vColor = aColor;
    // Under the storm a mark is covered in proportion to the opacity in front of it.
    // (The volume may have been cast at reduced resolution: its pixel holding the anchor.)
    if (uHasVolume != 0) {
        vec2 size = vec2(textureSize(uVolume, 0));
        ivec2 at = size == uViewport ? ivec2(aAnchorPixel) : ivec2(aAnchorPixel * size / uViewport);
        vColor.a *= 1.0 - texelFetch(uVolume, at, 0).a;
    }
    vKind = aKind;
    gl_Position = hidden ? vec4(2.0, 2.0, 2.0, 1.0)
                         : vec4(aPixel / uViewport * 2.0 - 1.0, 0.0, 1.0);
}
