/* placeholder: colormap is being written */
typedef int taxis_placeholder_colormap;
