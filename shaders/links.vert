#version 330 core
// links: each segment is a quad built on the CPU in viewport pixels, u_width
// wide plus half a pixel each side for the antialiased edge. (Instancing
// costs microseconds an instance in llvmpipe; plain triangles do not.)
layout(location = 0) in vec3 a_pos;     // x, y (viewport pixels), signed distance across (pixels)
layout(location = 1) in vec4 a_color;   // from the link colormap (weight / max)
uniform vec2 u_viewport;                // viewport size in pixels
out vec4 v_color;
out float v_across;
void main()
{
    v_color = a_color;
    v_across = a_pos.z;
    gl_Position = vec4(a_pos.xy / (0.5 * u_viewport) - 1.0, 0.0, 1.0);
}
