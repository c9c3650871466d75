#version 330 core
// heatmap: a P x P field (already scaled, log applied on the CPU) mapped
// through a 256-entry colormap; GL_NEAREST keeps each patch a flat cell.
// In colorbar mode the value is the vertical coordinate itself.
in vec2 v_uv;
out vec4 frag;
uniform sampler2D u_field;
uniform sampler2D u_cmap;
uniform float u_lo;
uniform float u_hi;
uniform int u_colorbar;
void main()
{
    float t = u_colorbar != 0 ? v_uv.y
                              : clamp((texture(u_field, v_uv).r - u_lo) / (u_hi - u_lo), 0.0, 1.0);
    frag = vec4(texture(u_cmap, vec2((t * 255.0 + 0.5) / 256.0, 0.5)).rgb, 1.0);
}
