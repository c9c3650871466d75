/* test_figure: the CPU-drawn figure outputs without GL: series plots from a
 * hand-written series.csv, and a montage composed from hand-made panels
 * (layout, panel pixels copied exactly, colorbar colours, errors). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "figure/figure.h"
#include "media/image.h"
#include "io/output.h"
#include "render/renderer.h"
#include "check.h"

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        perror(path);
        exit(1);
    }
    fputs(text, f);
    fclose(f);
}

static int count_color(const struct taxis_image *im, int r, int g, int b, int tol)
{
    int n = 0;
    for (int k = 0; k < im->width * im->height; k++) {
        const uint8_t *p = im->rgb + 3 * k;
        if (abs(p[0] - r) <= tol && abs(p[1] - g) <= tol && abs(p[2] - b) <= tol) n++;
    }
    return n;
}

static void test_plots(const char *dir)
{
    char path[1200], err[1024];
    snprintf(path, sizeof path, "%s/series.csv", dir);
    FILE *f = fopen(path, "w");
    fprintf(f, "step,time,structures,active,mass,max_density,signal_total\n");
    for (int s = 1; s <= 100; s++) fprintf(f, "%d,%g,%d,%d,1,1,1\n", s, s * 1e-3, s / 20, 2 * s);
    fclose(f);
    CHECKF(taxis_plot_series(path, dir, "t", 200, NULL, err, sizeof err) == 0, "plots: %s", err);
    const char *names[2] = { "structures.png", "active.png" };
    for (int i = 0; i < 2; i++) {
        struct taxis_image im = { 0 };
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        CHECKF(taxis_png_read(path, &im, err, sizeof err) == 0, "%s", err);
        if (!im.rgb) continue;
        CHECKF(im.width == 800 && im.height == 500, "%s is %dx%d", names[i], im.width, im.height);
        CHECKF(im.rgb[0] == 255 && im.rgb[1] == 255 && im.rgb[2] == 255, "white background");
        CHECKF(count_color(&im, 31, 119, 180, 2) > 200, "%s: a solid blue line", names[i]);
        CHECKF(count_color(&im, 25, 25, 25, 0) > 1500, "%s: axes and text in ink", names[i]);
        taxis_image_free(&im);
    }
    /* A missing series is an error with the file named. */
    snprintf(path, sizeof path, "%s/none.csv", dir);
    CHECKF(taxis_plot_series(path, dir, "t", 200, NULL, err, sizeof err) == -1 && strstr(err, "none.csv"),
           "missing series: %s", err);
}

static void test_compose(const char *dir)
{
    char path[1200], err[1024];
    const int S = 64;
    snprintf(path, sizeof path, "%s/run/panels", dir);
    CHECKF(taxis_mkdirs(path, err, sizeof err) == 0, "%s", err);
    uint8_t *rgb = malloc((size_t)S * S * 3);
    for (int k = 0; k < S * S; k++) {
        rgb[3 * k] = 200;
        rgb[3 * k + 1] = 10;
        rgb[3 * k + 2] = 30;
    }
    for (int i = 0; i < 2; i++) {
        snprintf(path, sizeof path, "%s/run/panels/%06d.png", dir, 10 * (i + 1));
        CHECKF(taxis_png_write_rgb(path, rgb, S, S, 1, err, sizeof err) == 0, "%s", err);
    }
    snprintf(path, sizeof path, "%s/run/panels/panels.txt", dir);
    write_file(path, "taxis-panels 1\nside 64\nfield signal\nscale linear\ncolormap 0\n"
                     "range 0 2\nparams N = 10, test\npanel 10 0.01 1 000010.png\n"
                     "panel 20 0.02 2 000020.png\n");
    snprintf(path, sizeof path, "%s/run", dir);
    const char *runs[2] = { path, path };
    char out[1200];
    snprintf(out, sizeof out, "%s/fig.png", dir);
    CHECKF(taxis_figure_compose(out, runs, 2, NULL, NULL, 0, NULL, 0, err, sizeof err) == 0, "compose: %s",
           err);
    struct taxis_image im = { 0 };
    CHECKF(taxis_png_read(out, &im, err, sizeof err) == 0, "%s", err);
    if (im.rgb) {
        /* Two runs of two panels: a 2x2 grid, four panels of exact pixels. */
        CHECKF(count_color(&im, 200, 10, 30, 0) == 4 * S * S, "4 panels copied exactly (%d px)",
               count_color(&im, 200, 10, 30, 0));
        CHECKF(im.width > 2 * S && im.height > 2 * S, "size %dx%d", im.width, im.height);
        uint8_t top[3], bottom[3];
        taxis_render_colormap_rgb(TAXIS_CMAP_VIRIDIS, 1.0, top);
        taxis_render_colormap_rgb(TAXIS_CMAP_VIRIDIS, 0.0, bottom);
        CHECKF(count_color(&im, top[0], top[1], top[2], 3) > 10, "colorbar top colour");
        CHECKF(count_color(&im, bottom[0], bottom[1], bottom[2], 3) > 10, "colorbar bottom colour");
        taxis_image_free(&im);
    }
    /* Past 26 panels the letters go on A, B, ...: the automatic caption
     * (one line a run, "(x)-(y): its parameters") draws exactly what the
     * same lines given as the caption, with its own line breaks, draw. */
    const char *many[14];
    char caption[1024] = "";
    for (int k = 0; k < 14; k++) {
        many[k] = path;
        char line[64];
        int a = 2 * k, b = a + 1;
        snprintf(line, sizeof line, "%s(%c)-(%c): N = 10, test", k ? "\n" : "",
                 a < 26 ? 'a' + a : 'A' + a - 26, b < 26 ? 'a' + b : 'A' + b - 26);
        strcat(caption, line);
    }
    char out2[1200];
    snprintf(out2, sizeof out2, "%s/fig2.png", dir);
    CHECKF(taxis_figure_compose(out, many, 14, NULL, NULL, 0, NULL, 0, err, sizeof err) == 0,
           "compose 28: %s", err);
    CHECKF(taxis_figure_compose(out2, many, 14, caption, NULL, 0, NULL, 0, err, sizeof err) == 0,
           "compose 28: %s", err);
    struct taxis_image auto_cap = { 0 }, given = { 0 };
    CHECKF(taxis_png_read(out, &auto_cap, err, sizeof err) == 0 &&
               taxis_png_read(out2, &given, err, sizeof err) == 0,
           "%s", err);
    CHECKF(auto_cap.rgb && given.rgb && auto_cap.width == given.width && auto_cap.height == given.height &&
               !memcmp(auto_cap.rgb, given.rgb, (size_t)given.width * (size_t)given.height * 3),
           "the automatic caption of 28 panels differs from its lines given as the caption");
    taxis_image_free(&auto_cap);
    taxis_image_free(&given);
    /* --labels: two runs that differ in one parameter, labelled a-b and
     * 1-2: the automatic caption says what differs after each run's labels,
     * then what they share, exactly as those lines given as the caption */
    char path2[1200];
    snprintf(path2, sizeof path2, "%s/run2/panels", dir);
    CHECKF(taxis_mkdirs(path2, err, sizeof err) == 0, "%s", err);
    for (int i = 0; i < 2; i++) {
        snprintf(path2, sizeof path2, "%s/run2/panels/%06d.png", dir, 10 * (i + 1));
        CHECKF(taxis_png_write_rgb(path2, rgb, S, S, 1, err, sizeof err) == 0, "%s", err);
    }
    snprintf(path2, sizeof path2, "%s/run2/panels/panels.txt", dir);
    write_file(path2, "taxis-panels 1\nside 64\nfield signal\nscale linear\ncolormap 0\n"
                      "range 0 2\nparams N = 10, learning on\npanel 10 0.01 1 000010.png\n"
                      "panel 20 0.02 2 000020.png\n");
    snprintf(path2, sizeof path2, "%s/run2", dir);
    const char *rows[2] = { path, path2 };
    CHECKF(taxis_figure_compose(out, rows, 2, NULL, "a-b,1-2", 0, NULL, 0, err, sizeof err) == 0,
           "labels: %s", err);
    CHECKF(taxis_figure_compose(out2, rows, 2, "(a)-(b): test; (1)-(2): learning on\nN = 10", "a-b,1-2", 0,
                                NULL, 0, err, sizeof err) == 0,
           "labels: %s", err);
    CHECKF(taxis_png_read(out, &auto_cap, err, sizeof err) == 0 &&
               taxis_png_read(out2, &given, err, sizeof err) == 0,
           "%s", err);
    CHECKF(auto_cap.rgb && given.rgb && auto_cap.width == given.width && auto_cap.height == given.height &&
               !memcmp(auto_cap.rgb, given.rgb, (size_t)given.width * (size_t)given.height * 3),
           "the caption of runs that differ is not 'what differs; what they share'");
    taxis_image_free(&auto_cap);
    taxis_image_free(&given);
    CHECKF(taxis_figure_compose(out, rows, 2, NULL, "a-c", 0, NULL, 0, err, sizeof err) == -1 &&
               strstr(err, "--labels names 3 panels, the runs have 4"),
           "3 labels for 4 panels: %s", err);
    snprintf(path, sizeof path, "%s/nowhere", dir);
    const char *bad[1] = { path };
    CHECKF(taxis_figure_compose(out, bad, 1, NULL, NULL, 0, NULL, 0, err, sizeof err) == -1 &&
               strstr(err, "panels.txt"),
           "missing panels: %s", err);
    free(rgb);
}

/* --labels lists: ranges of letters or integers and single labels. */
static void test_labels(void)
{
    char lab[16][8], err[256];
    CHECK(taxis_figure_labels("a-d,1-4", lab, 16, err, sizeof err) == 8);
    CHECK(!strcmp(lab[0], "a") && !strcmp(lab[3], "d") && !strcmp(lab[4], "1") && !strcmp(lab[7], "4"));
    CHECK(taxis_figure_labels("A-C, x,10-12", lab, 16, err, sizeof err) == 7);
    CHECK(!strcmp(lab[2], "C") && !strcmp(lab[3], "x") && !strcmp(lab[4], "10") && !strcmp(lab[6], "12"));
    const char *bad[] = { "d-a", "a-", "1-b", "a-D", "eightchr", "4-2", "", "," };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++)
        CHECKF(taxis_figure_labels(bad[k], lab, 16, err, sizeof err) == -1 && strstr(err, "--labels"),
               "'%s' taken: %s", bad[k], err);
    CHECKF(taxis_figure_labels("a-z", lab, 16, err, sizeof err) == -1 &&
               strstr(err, "more labels than panels"),
           "26 labels into 16: %s", err);
}

int main(void)
{
    test_labels();
    char dir[] = "/tmp/test_figure.XXXXXX";
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    test_plots(dir);
    test_compose(dir);
    if (check_failures) {
        fprintf(stderr, "test_figure: %d failure(s), files kept in %s\n", check_failures, dir);
        return 1;
    }
    char cmd[200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) fprintf(stderr, "test_figure: could not remove %s\n", dir);
    printf("test_figure: ok\n");
    return 0;
}
