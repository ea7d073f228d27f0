#version 450 core
// One layer of the surfaces that let light through (glass), peeled front to back (Everitt's
// depth peeling): of the fragments in front of the nearest opaque surface and behind the layer
// before, the nearest wins. Writes the pane's element id + 1 (hemicube.vert's triangle_item), with
// kBackSide set where it shows its back (which passes light, and receives only on a two-sided
// pane).

flat in uint triangle_item;
uniform bool first_layer;     // no layer in front to peel
layout(binding = 0) uniform sampler2D opaque_depth;
layout(binding = 1) uniform sampler2D nearer_depth;  // the layer before's
layout(location = 0) out uint item_out;

const uint kBackSide = 0x80000000u;

void main() {
  // Reversed Z: greater is nearer.
  const ivec2 pixel = ivec2(gl_FragCoord.xy);
  if (gl_FragCoord.z <= texelFetch(opaque_depth, pixel, 0).r) discard;
  if (!first_layer && gl_FragCoord.z >= texelFetch(nearer_depth, pixel, 0).r) discard;
  item_out = gl_FrontFacing ? triangle_item : triangle_item | kBackSide;
}
