#version 330 core
// links: colour from the link colormap, edge coverage from the distance to
// the centre line.
in float v_t;
in float v_across;
out vec4 frag;
uniform sampler2D u_cmap;
uniform float u_width;
void main()
{
    float alpha = clamp(0.5 * u_width + 0.5 - abs(v_across), 0.0, 1.0);
    if (alpha <= 0.0) discard;
    frag = vec4(texture(u_cmap, vec2((v_t * 255.0 + 0.5) / 256.0, 0.5)).rgb, alpha);
}
