#version 330 core
// particles: an antialiased disc of radius u_radius pixels; discs of 3 px
// and more get a thin darker rim so they stay distinct over any heatmap.
in vec4 v_color;
out vec4 frag;
uniform float u_size;
uniform float u_radius;
void main()
{
    float d = length(gl_PointCoord - vec2(0.5)) * u_size;
    float alpha = clamp(u_radius + 0.5 - d, 0.0, 1.0);
    if (alpha <= 0.0) discard;
    vec3 c = v_color.rgb;
    if (u_radius >= 3.0) c = mix(c, c * 0.35, clamp(d - (u_radius - 1.6), 0.0, 1.0));
    frag = vec4(c, alpha * v_color.a);
}
