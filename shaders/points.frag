#version 330 core
// particles: an antialiased disc of radius u_radius pixels with a thin
// darker rim, so discs stay distinct over any heatmap colour.
in vec4 v_color;
out vec4 frag;
uniform float u_size;
uniform float u_radius;
void main()
{
    float d = length(gl_PointCoord - vec2(0.5)) * u_size;
    float alpha = clamp(u_radius + 0.5 - d, 0.0, 1.0);
    if (alpha <= 0.0) discard;
    float rim = u_radius >= 3.0 ? smoothstep(u_radius - 1.6, u_radius - 0.6, d) : 0.0;
    frag = vec4(mix(v_color.rgb, v_color.rgb * 0.35, rim), alpha * v_color.a);
}
