/* placeholder: text is being written */
typedef int taxis_placeholder_text;
