#version 450 core
#include "cycle_a.glsl"
void main() {}
