// The frame's camera, one uniform block every pass reads (filled once per frame by
// frame::CameraBlock, engine/frame/include/atmoglobe/frame/camera_block.hpp, member for member),
// and camera-relative ray generation for the full-screen ray passes. Space: scene axes
// (Earth-centred orientation) translated so the camera is the origin; metres.
#include "common_bindings.glsl"

layout(std140, binding = ATMO_BLOCK_CAMERA) uniform CameraBlock {
    mat4 uViewProjection;  // camera-relative scene → clip
    vec3 uCamForward;      // unit view direction
    float uNear;           // metres; reversed-Z depth = uNear / view-axis distance
    vec3 uCamRight;        // right · tan(fovY/2) · aspect
    float uEarthRadius;    // metres
    vec3 uCamUp;           // up · tan(fovY/2)
    float uEarthC;         // (|c| − R)(|c| + R), metres², formed in double on the CPU
    vec3 uEarthCenter;     // Earth's centre minus the camera position, metres
    float uPixelAngle;     // radians per pixel
    vec2 uViewport;        // pixels
};

vec3 cameraRayDirection(vec2 fragCoord) {
    vec2 ndc = fragCoord / uViewport * 2.0 - 1.0;
    return normalize(uCamForward + ndc.x * uCamRight + ndc.y * uCamUp);
}

// The pixel of a full-resolution target of `fullSize` (the G-buffer) holding this fragment's
// centre, where the pass runs at a reduced resolution (the camera block's viewport; at full
// resolution, the fragment's own). One expression for every pass that needs it (the march and
// the peel passes), so each finds the same pixel.
ivec2 fullResolutionPixel(vec2 fragCoord, ivec2 fullSize) {
    return ivec2(fragCoord * (vec2(fullSize) / uViewport));
}

// Reversed-Z depth of a camera-relative point in front of the camera.
float reversedDepth(vec3 p) {
    return uNear / dot(p, uCamForward);
}
