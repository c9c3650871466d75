#version 330 core
// links: one instanced quad per segment, expanded to u_width pixels (plus
// one pixel of antialiasing) around the segment in pixel space.
layout(location = 0) in vec4 a_seg;     // x0, y0, x1, y1 (domain units)
layout(location = 1) in float a_t;      // colour coordinate (weight / max)
uniform float u_inv_a;
uniform vec2 u_viewport;                // viewport size in pixels
uniform float u_width;
out float v_t;
out float v_across;                     // signed distance from the centre line, pixels
void main()
{
    vec2 half_vp = 0.5 * u_viewport;
    vec2 p0 = (a_seg.xy * u_inv_a + 1.0) * half_vp;
    vec2 p1 = (a_seg.zw * u_inv_a + 1.0) * half_vp;
    vec2 d = p1 - p0;
    float len = length(d);
    vec2 dir = len > 1e-6 ? d / len : vec2(1.0, 0.0);
    vec2 nrm = vec2(-dir.y, dir.x);
    float h = 0.5 * u_width + 1.0;
    float along = float(gl_VertexID & 1);
    float side = float((gl_VertexID >> 1) & 1) * 2.0 - 1.0;
    vec2 p = mix(p0, p1, along) + dir * (along * 2.0 - 1.0) * 0.5 + nrm * side * h;
    v_t = a_t;
    v_across = side * h;
    gl_Position = vec4(p / half_vp - 1.0, 0.0, 1.0);
}
