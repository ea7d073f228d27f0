#version 450 core
// Linear radiosity in, display sRGB out: exposure, a tone curve, then the transfer function.

in vec3 radiosity;
in vec3 back_radiosity;
in vec3 view_offset;
in vec3 passed;
flat in float culled_from_behind;

uniform float exposure;
uniform int tone_map;     // 0 clamp, 1 Reinhard, 2 ACES (Narkowicz's fit)
uniform float gamma;      // 0 selects the exact sRGB curve
uniform float headlight;  // 0 for radiosity; > 0 shades by the view angle to show the shape
uniform vec4 overlay;     // alpha > 0: draw this colour instead (wireframe, highlights)

layout(location = 0, index = 0) out vec4 fragment_color;
// The second source of the blend: what of the picture behind shows through (0 where opaque,
// and ignored there, where blending is off).
layout(location = 0, index = 1) out vec4 pass_through;

vec3 tone(vec3 c) {
  if (tone_map == 1) return c / (1.0 + c);
  if (tone_map == 2) {
    return clamp((c * (2.51 * c + 0.03)) / (c * (2.43 * c + 0.59) + 0.14), 0.0, 1.0);
  }
  return clamp(c, 0.0, 1.0);
}

vec3 encode(vec3 c) {
  if (gamma > 0.0) return pow(c, vec3(1.0 / gamma));
  vec3 low = 12.92 * c;
  vec3 high = 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055;
  return mix(low, high, step(vec3(0.0031308), c));
}

void main() {
  // glTF draws a material that is not doubleSided from the front only, so a room seen from
  // outside shows its inside; per fragment, since one draw holds both kinds of material.
  if (culled_from_behind > 0.5 && !gl_FrontFacing) discard;
  pass_through = vec4(passed, 0.0);
  if (overlay.a > 0.0) {
    fragment_color = overlay;
    return;
  }
  // A two-sided surface shows each side its own radiosity.
  vec3 color = (gl_FrontFacing ? radiosity : back_radiosity) * exposure;
  if (headlight > 0.0) {
    // Flat facet normal from screen-space derivatives: the mesh carries no normals.
    vec3 facet = normalize(cross(dFdx(view_offset), dFdy(view_offset)));
    float facing = abs(dot(facet, normalize(view_offset)));
    color *= mix(1.0, facing, headlight);
  }
  fragment_color = vec4(encode(tone(color)), 1.0);
}
