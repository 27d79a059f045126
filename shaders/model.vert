#version 450 core
#include "common_camera.glsl"
// Pass 1, glTF models: model metres to camera-relative scene metres by a matrix formed in double
// on the CPU with the eye subtracted (globe::ModelPass), so a model 1 m across stays still seen
// from 20 000 km.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;

uniform mat3 uLinear;     // model axes in scene axes, scaled
uniform vec3 uOriginRel;  // the model's origin minus the camera, metres
uniform mat3 uNormal;     // normals' transform (inverse transpose of uLinear)

out vec3 vRel;
out vec3 vNormal;
out vec2 vUv;

void main() {
    vRel = uOriginRel + uLinear * aPosition;
    vNormal = uNormal * aNormal;
    vUv = aUv;
    gl_Position = uViewProjection * vec4(vRel, 1.0);
}
