#version 330 core
// overlay: coverage from the glyph atlas (its corner texel is solid, for
// rectangles) times the vertex colour.
in vec2 v_uv;
in vec4 v_color;
out vec4 frag;
uniform sampler2D u_atlas;
void main()
{
    float a = texture(u_atlas, v_uv).r * v_color.a;
    if (a <= 0.0) discard;
    frag = vec4(v_color.rgb, a);
}
