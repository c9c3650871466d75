/* placeholder: image is being written */
typedef int taxis_placeholder_image;
