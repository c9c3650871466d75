#version 330 core
// links: one GL line per segment (llvmpipe sets up a line as one primitive;
// a CPU-built quad was two long thin triangles, each visiting every block
// the segment crosses). The line's unit normal and offset are computed once
// per vertex, so the fragment shader's distance to the centre line is one
// dot product.
layout(location = 0) in vec4 a_seg;     // this end xy, other end zw (viewport pixels)
layout(location = 1) in vec4 a_color;   // from the link colormap (weight / max)
uniform vec2 u_viewport;                // viewport size in pixels
uniform vec2 u_origin;                  // viewport origin in window pixels
flat out vec3 v_line;                   // unit normal (window pixels) and offset
flat out vec4 v_color;
void main()
{
    vec2 d = a_seg.zw - a_seg.xy;
    float len = max(length(d), 1e-6);
    vec2 n = vec2(-d.y, d.x) / len;
    v_line = vec3(n, dot(a_seg.xy + u_origin, n));
    v_color = a_color;
    gl_Position = vec4(a_seg.xy / (0.5 * u_viewport) - 1.0, 0.0, 1.0);
}
