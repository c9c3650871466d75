#version 330 core
// overlay: text glyphs and solid rectangles in frame pixels (y down).
layout(location = 0) in vec4 a_pos_uv;  // x, y (pixels), u, v (atlas)
layout(location = 1) in vec4 a_color;
uniform vec2 u_frame;                   // frame size in pixels
out vec2 v_uv;
out vec4 v_color;
void main()
{
    v_uv = a_pos_uv.zw;
    v_color = a_color;
    vec2 ndc = a_pos_uv.xy / u_frame * 2.0 - 1.0;
    gl_Position = vec4(ndc.x, -ndc.y, 0.0, 1.0);
}
