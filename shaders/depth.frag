#version 450 core
// Depth alone: no colour output, so the rasteriser writes depth from its early test.

void main() {}
