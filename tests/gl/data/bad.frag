#version 450 core
#include "lib/broken.glsl"
out vec4 color;
void main() { color = vec4(broken()); }
