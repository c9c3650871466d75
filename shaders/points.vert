#version 330 core
// particles: one GL point per agent, in domain coordinates [-a, a]^2.
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec4 a_color;
uniform float u_inv_a;          // 1 / half width
uniform float u_size;           // sprite size in pixels (disc + 1 px of edge)
out vec4 v_color;
void main()
{
    v_color = a_color;
    gl_Position = vec4(a_pos * u_inv_a, 0.0, 1.0);
    gl_PointSize = u_size;
}
