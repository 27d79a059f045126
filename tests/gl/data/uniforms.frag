#version 450 core
// For the unknown-uniform check: one uniform used, one declared but optimised out.
uniform float uUsed;
uniform float uUnused;
out vec4 color;
void main() { color = vec4(uUsed); }
