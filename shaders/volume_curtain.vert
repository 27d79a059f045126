#version 450 core
// A section's curtain (volume::CurtainMesh): triangles in the segments' planes, vertices
// relative to the curtain's origin, drawn camera-relative; the fragment shader
// (volume_slice.frag, CURTAIN) gets the camera-relative position.
layout(location = 0) in vec3 aPosition;
#include "common_camera.glsl"

uniform vec3 uCurtainOriginRel;  // curtain origin minus camera, metres (formed in double)
out vec3 vPosition;
void main() {
    vPosition = aPosition + uCurtainOriginRel;
    gl_Position = uViewProjection * vec4(vPosition, 1.0);
}
