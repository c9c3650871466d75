/* placeholder: detect is being written */
typedef int taxis_placeholder_detect;
