#version 450 core
#include "lib/util.glsl"
out vec4 color;
void main() { color = vec4(helper(), VALUE, 0.0, 1.0); }
