#version 330 core
// heatmap: the P x P cells, already mapped through the 256-entry colormap
// table on the CPU (one fetch a fragment: llvmpipe fill rate is the budget).
// The cell comes from the pixel position in exact arithmetic, so each patch
// is a flat cell with the same edges on every backend. In colorbar mode the
// value is the vertical coordinate, looked up in the 1D colormap texture.
in vec2 v_uv;
out vec4 frag;
uniform sampler2D u_field;      // RGBA8 cells, row 0 at y = -a
uniform sampler2D u_cmap;       // 256 x 1 colormap
uniform int u_colorbar;
uniform vec3 u_grid;            // viewport origin x, y (window pixels), pixels per cell
void main()
{
    if (u_colorbar != 0) {
        frag = vec4(texture(u_cmap, vec2((v_uv.y * 255.0 + 0.5) / 256.0, 0.5)).rgb, 1.0);
    } else {
        int P = textureSize(u_field, 0).x;
        ivec2 cell = clamp(ivec2(floor((gl_FragCoord.xy - u_grid.xy) / u_grid.z)), ivec2(0), ivec2(P - 1));
        frag = vec4(texelFetch(u_field, cell, 0).rgb, 1.0);
    }
}
