#version 330 core
// links: one GL line per segment (llvmpipe sets up a line as one primitive;
// a CPU-built quad was two long thin triangles, each visiting every block
// the segment crosses). Both ends travel with each vertex so the fragment
// shader can compute its distance to the centre line.
layout(location = 0) in vec4 a_seg;     // this end xy, other end zw (viewport pixels)
layout(location = 1) in vec4 a_color;   // from the link colormap (weight / max)
uniform vec2 u_viewport;                // viewport size in pixels
flat out vec4 v_seg;
flat out vec4 v_color;
void main()
{
    v_seg = a_seg;
    v_color = a_color;
    gl_Position = vec4(a_seg.xy / (0.5 * u_viewport) - 1.0, 0.0, 1.0);
}
