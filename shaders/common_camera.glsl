// Camera-relative ray generation shared by every full-screen ray pass. Space: scene axes
// (Earth-centred orientation) translated so the camera is the origin; metres.
uniform vec3 uCamForward;   // unit view direction
uniform vec3 uCamRight;     // right · tan(fovY/2) · aspect
uniform vec3 uCamUp;        // up · tan(fovY/2)
uniform vec2 uViewport;     // pixels
uniform float uNear;        // metres; reversed-Z depth = uNear / view-axis distance
uniform mat4 uViewProjection;  // camera-relative scene → clip

vec3 cameraRayDirection(vec2 fragCoord) {
    vec2 ndc = fragCoord / uViewport * 2.0 - 1.0;
    return normalize(uCamForward + ndc.x * uCamRight + ndc.y * uCamUp);
}

// Reversed-Z depth of a camera-relative point in front of the camera.
float reversedDepth(vec3 p) {
    return uNear / dot(p, uCamForward);
}
