#version 450 core
// Writes the camera-relative position of the nearest front face (entry) or farthest back face
// (exit); w = 1 marks a covered pixel.
in vec3 vRel;
layout(location = 0) out vec4 outPosition;
void main() { outPosition = vec4(vRel, 1.0); }
