#version 450 core
// GlWindow::Present with dithering: a 16-bit frame to the window's 8-bit framebuffer by
// image/color.h DitherTo8Bit's ordered dithering, in the same integers (the window test
// compares what the display shows with DitherTo8Bit bit for bit).
uniform usampler2D frame;  // RGBA16UI, the image's rows top first (row y at texel row y)

layout(location = 0) out vec4 out_color;

const uint kBayer[16] = uint[](0u, 8u, 2u, 10u, 12u, 4u, 14u, 6u, 3u, 11u, 1u, 9u, 15u, 7u, 13u, 5u);

void main() {
  ivec2 size = textureSize(frame, 0);
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  pixel.y = size.y - 1 - pixel.y;  // GL's window rows are bottom first
  uvec3 v = texelFetch(frame, pixel, 0).rgb;
  // floor(v / 257 + (2b + 1) / 32) in integers: the threshold (b + 1/2) / 16 of the cell.
  uint offset = 257u * (2u * kBayer[(pixel.y % 4) * 4 + pixel.x % 4] + 1u);
  uvec3 level = (32u * v + offset) / 8224u;
  out_color = vec4(vec3(level) / 255.0, 1.0);  // written to 8 bits as round(255 x) = level
}
