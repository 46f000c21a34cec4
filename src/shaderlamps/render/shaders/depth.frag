#version 450 core
// Shadow-map pass: depth only.
void main() {}
