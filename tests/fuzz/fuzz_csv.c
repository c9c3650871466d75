/* fuzz_csv: the init-positions CSV reader on any bytes. Oracle: a file it
 * accepts gives only finite positions; a refusal names the file. */
#include <math.h>

#include "taxis/sim.h"
#include "scene/positions.h"

#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[1024] = "";
    double *x = NULL, *y = NULL;
    const char *path = fuzz_file("positions.csv", data, size);
    long n = taxis_read_positions(path, &x, &y, err, sizeof err);
    if (n < 0) {
        if (!strstr(err, path)) abort();
        return 0;
    }
    for (long i = 0; i < n; i++)
        if (!isfinite(x[i]) || !isfinite(y[i])) abort();
    free(x);
    free(y);
    return 0;
}
