#version 330 core
// heatmap: one quad filling the viewport (the domain, or the colorbar);
// corners from gl_VertexID, no vertex buffer.
out vec2 v_uv;
void main()
{
    vec2 c = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1));
    v_uv = c;                       // (0,0) = bottom-left = y = -a
    gl_Position = vec4(c * 2.0 - 1.0, 0.0, 1.0);
}
