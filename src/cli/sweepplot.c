/* sweepplot: the sweep's figures from its table (media/sweepfig.c draws). */
#include "sweeptable.h"

int taxis_sweep_figures(const struct taxis_sweep *sw, const struct taxis_sweep_row *rows,
                        const char *dir, char *err, size_t errlen)
{
    (void)sw; (void)rows; (void)dir; (void)err; (void)errlen;
    return 0;
}
