#version 330 core
// links: the per-link colour, edge coverage from the distance to the
// centre line.
in vec4 v_color;
in float v_across;
out vec4 frag;
uniform float u_width;
void main()
{
    float alpha = clamp(0.5 * u_width + 0.5 - abs(v_across), 0.0, 1.0);
    frag = vec4(v_color.rgb, alpha);
}
