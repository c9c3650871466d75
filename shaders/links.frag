#version 330 core
// links: the per-link colour, edge coverage from the distance to the centre
// line (u_width wide plus a one-pixel ramp: the line is rasterised wider).
flat in vec3 v_line;
flat in vec4 v_color;
out vec4 frag;
uniform float u_width;
void main()
{
    float across = abs(dot(gl_FragCoord.xy, v_line.xy) - v_line.z);
    float alpha = clamp(0.5 * u_width + 0.5 - across, 0.0, 1.0);
    frag = vec4(v_color.rgb, alpha);
}
