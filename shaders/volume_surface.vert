#version 450 core
// The meshes of the volume's surfaces that are not a sphere: a section's curtain
// (volume::CurtainMesh, triangles in the segments' planes) and a slice above ground
// (volume::GroundMesh, a grid over the extent at R + (g + H)·k). Vertices relative to the
// mesh's origin, drawn camera-relative; the fragment shader (volume_slice.frag, CURTAIN or
// ABOVE_GROUND) gets the camera-relative position.
layout(location = 0) in vec3 aPosition;
#include "common_camera.glsl"

uniform vec3 uMeshOriginRel;  // mesh origin minus camera, metres (formed in double), mesh axes
uniform mat3 uMeshToScene;    // the mesh's axes → the scene's: a ground mesh lies in the grid's
out vec3 vPosition;
void main() {
    vPosition = uMeshToScene * (aPosition + uMeshOriginRel);
    gl_Position = uViewProjection * vec4(vPosition, 1.0);
}
