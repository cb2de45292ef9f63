/* Phase diagrams (threads against point-by-point classification, boundaries against
 * afsim_lsa_find_boundary along the same line), their HDF5 file read back with the HDF5
 * API, dispersion and boundary files, figures, and bad axes. */
#include <hdf5.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "afsim/lsa.h"
#include "testutil.h"

static int file_size(const char *p) {
  struct stat sb;
  return stat(p, &sb) == 0 ? (int)sb.st_size : -1;
}

/* The rank of dataset name in f (-1 if it cannot be opened); its extents into dims (rank <= 3). */
static int dataset_dims(hid_t f, const char *name, hsize_t dims[3]) {
  hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  if (d < 0) return -1;
  hid_t sp = H5Dget_space(d);
  int rank = H5Sget_simple_extent_ndims(sp);
  if (rank >= 0 && rank <= 3) H5Sget_simple_extent_dims(sp, dims, NULL);
  H5Sclose(sp);
  H5Dclose(d);
  return rank;
}

static void base(afsim_config *cfg, afsim_lsa_problem *pb) {
  afsim_error err;
  afsim_config_defaults(cfg);
  afsim_config_finalize(cfg, &err);
  afsim_lsa_problem_from_config(pb, cfg);
  afsim_lsa_problem_set_modes(pb, 0, 6, 0, &err);
}

static void test_phase(void) {
  afsim_config cfg;
  afsim_lsa_problem pb;
  base(&cfg, &pb);
  afsim_lsa_axis xa = {AFSIM_LSA_PE, 0, 40, 41}, ya = {AFSIM_LSA_BETA, 0, 3, 21};
  afsim_lsa_phase *ph;
  afsim_error err;
  CHECK(afsim_lsa_phase_compute(&pb, &xa, &ya, 2, 0, &ph, &err) == AFSIM_OK);
  CHECK(ph->nx == 41 && ph->ny == 21 && ph->x[40] == 40 && ph->y[20] == 3 && ph->tol == 1e-8);
  long counts[3] = {0, 0, 0};
  for (size_t j = 0; j < ph->ny; j++)
    for (size_t i = 0; i < ph->nx; i++) {
      afsim_lsa_problem w = pb;
      w.model.Pe = ph->x[i];
      w.model.beta = ph->y[j];
      afsim_lsa_point pt;
      afsim_lsa_classify(&w, &pt);
      size_t p = j * ph->nx + i;
      CHECK(ph->cls[p] == (signed char)pt.cls && ph->growth[p] == pt.growth && ph->frequency[p] == pt.frequency &&
            ph->mixed[p] == pt.mixed);
      counts[pt.cls]++;
    }
  CHECK(counts[0] == ph->counts[0] && counts[1] == ph->counts[1] && counts[2] == ph->counts[2]);
  CHECK(counts[0] > 0 && counts[1] > 0 && counts[2] > 0);
  /* each row's boundary is the boundary search along Pe with the row's scan */
  for (size_t j = 0; j < ph->ny; j++) {
    afsim_lsa_problem w = pb;
    w.model.beta = ph->y[j];
    afsim_lsa_search s = {.param = AFSIM_LSA_PE, .from = 0, .to = 40, .scan = 40};
    afsim_lsa_boundary b;
    CHECK(afsim_lsa_find_boundary(&w, &s, &b, &err) == AFSIM_OK);
    CHECK((isnan(b.stable_to_unstable) && isnan(ph->row_stable[j])) ||
          fabs(b.stable_to_unstable - ph->row_stable[j]) <= 1e-12);
    CHECK((isnan(b.oscillatory_to_stationary) && isnan(ph->row_oscillatory[j])) ||
          fabs(b.oscillatory_to_stationary - ph->row_oscillatory[j]) <= 1e-12);
  }
  /* beta > 1 rows: stable -> oscillatory at the same Pe; the exact onset */
  double onset = afsim_lsa_pe_onset(&pb, NULL, NULL, NULL);
  for (size_t j = 0; j < ph->ny; j++)
    if (ph->y[j] >= 1.2) CHECK(fabs(ph->row_stable[j] - onset) <= 5e-9);
  /* one thread gives the same bytes */
  afsim_lsa_phase *ph1;
  CHECK(afsim_lsa_phase_compute(&pb, &xa, &ya, 1, 0, &ph1, &err) == AFSIM_OK);
  CHECK(memcmp(ph1->cls, ph->cls, ph->nx * ph->ny) == 0);
  CHECK(memcmp(ph1->growth, ph->growth, ph->nx * ph->ny * sizeof(double)) == 0);
  CHECK(memcmp(ph1->col_stable, ph->col_stable, ph->nx * sizeof(double)) == 0);
  afsim_lsa_phase_free(ph1);

  /* the file */
  char path[512], png[512];
  snprintf(path, sizeof path, "%s/lsa_phase_test.h5", test_tmpdir());
  snprintf(png, sizeof png, "%s/lsa_phase_test.png", test_tmpdir());
  unlink(path);
  unlink(png);
  CHECK(afsim_lsa_phase_write(ph, &pb, &cfg, path, &err) == AFSIM_OK);
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  CHECK(f >= 0);
  if (f >= 0) {
    hsize_t dims[3];
    CHECK(dataset_dims(f, "class", dims) == 2);
    CHECK(dims[0] == 21 && dims[1] == 41);
    hid_t d = H5Dopen2(f, "class", H5P_DEFAULT);
    hid_t t = H5Dget_type(d);
    CHECK(H5Tget_size(t) == 1 && H5Tget_class(t) == H5T_INTEGER && H5Tget_sign(t) == H5T_SGN_2);
    signed char *cls = malloc(21 * 41);
    H5Dread(d, H5T_NATIVE_SCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, cls);
    CHECK(memcmp(cls, ph->cls, 21 * 41) == 0);
    free(cls);
    H5Tclose(t);
    H5Dclose(d);
    const char *names[] = {"growth", "frequency", "x", "y", "mixed", "boundary/col_stable_unstable",
                           "boundary/row_oscillatory_stationary"};
    CHECK(H5Lexists(f, "boundary", H5P_DEFAULT) > 0);
    for (int i = 0; i < 7; i++) CHECK_MSG(H5Oexists_by_name(f, names[i], H5P_DEFAULT) > 0, "%s", names[i]);
    double y[21];
    d = H5Dopen2(f, "y", H5P_DEFAULT);
    H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, y);
    H5Dclose(d);
    CHECK(y[0] == 0 && y[20] == 3);
    const char *attrs[] = {"model.Pe", "model.R", "model.alpha", "domain.L", "x_key", "y_key", "rule", "kmax",
                           "count_stable", "config"};
    for (int i = 0; i < 10; i++) CHECK_MSG(H5Aexists(f, attrs[i]) > 0, "attribute %s", attrs[i]);
    hid_t a = H5Aopen(f, "kmax", H5P_DEFAULT);
    double kmax = 0;
    H5Aread(a, H5T_NATIVE_DOUBLE, &kmax);
    H5Aclose(a);
    CHECK(kmax == 6);
    H5Fclose(f);
  }
  CHECK(afsim_lsa_phase_plot(ph, &pb, png, &err) == AFSIM_OK);
  CHECK(file_size(png) > 1000);
  afsim_lsa_phase_free(ph);

  /* bad axes, and a box with an invalid corner: nothing computed */
  afsim_lsa_axis bad = {AFSIM_LSA_PE, 0, 40, 1};
  CHECK(afsim_lsa_phase_compute(&pb, &bad, &ya, 1, 0, &ph, &err) == AFSIM_ERR_INPUT && !ph);
  bad = (afsim_lsa_axis){AFSIM_LSA_PE, 40, 40, 5};
  CHECK(afsim_lsa_phase_compute(&pb, &bad, &ya, 1, 0, &ph, &err) == AFSIM_ERR_INPUT && strstr(err.msg, "start"));
  bad = (afsim_lsa_axis){AFSIM_LSA_BETA, 0, 1, 5};
  CHECK(afsim_lsa_phase_compute(&pb, &bad, &ya, 1, 0, &ph, &err) == AFSIM_ERR_INPUT);
  bad = (afsim_lsa_axis){AFSIM_LSA_ALPHA, -0.5, 1, 5};
  CHECK(afsim_lsa_phase_compute(&pb, &xa, &bad, 1, 0, &ph, &err) == AFSIM_ERR_INPUT && strstr(err.msg, "alpha"));
}

static int count_lines(const char *path) {
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  int n = 0, c;
  while ((c = fgetc(f)) != EOF) n += c == '\n';
  fclose(f);
  return n;
}

static void test_dispersion_and_boundary_files(void) {
  afsim_config cfg;
  afsim_lsa_problem pbs[2];
  base(&cfg, &pbs[0]);
  pbs[1] = pbs[0];
  pbs[0].model.Pe = 9;
  pbs[1].model.Pe = 15;
  afsim_error err;
  char csv[512], h5[512], png[512];
  snprintf(csv, sizeof csv, "%s/lsa_disp_test.csv", test_tmpdir());
  snprintf(h5, sizeof h5, "%s/lsa_disp_test.h5", test_tmpdir());
  snprintf(png, sizeof png, "%s/lsa_disp_test.png", test_tmpdir());
  CHECK(afsim_lsa_dispersion_write(2, pbs, &cfg, csv, &err) == AFSIM_OK);
  CHECK(count_lines(csv) == 1 + 2 * 143);
  FILE *f = fopen(csv, "r");
  char line[512];
  CHECK(fgets(line, sizeof line, f) && !strcmp(line, "panel,n,m,k,re1,re2,im1,im2\n"));
  int panel, n, m;
  double k, re1, re2, im1, im2;
  CHECK(fscanf(f, "%d,%d,%d,%lf,%lf,%lf,%lf,%lf", &panel, &n, &m, &k, &re1, &re2, &im1, &im2) == 8);
  double re[2], im[2];
  afsim_lsa_eigenvalues(&pbs[0].model, k * k, 1, re, im);
  CHECK(panel == 0 && n == 1 && m == 0 && re1 == re[0] && im1 == im[0]);
  fclose(f);
  CHECK(afsim_lsa_dispersion_write(2, pbs, &cfg, h5, &err) == AFSIM_OK);
  hid_t fh = H5Fopen(h5, H5F_ACC_RDONLY, H5P_DEFAULT);
  CHECK(fh >= 0);
  if (fh >= 0) {
    hsize_t dims[3];
    CHECK(dataset_dims(fh, "re", dims) == 3);
    CHECK(dims[0] == 2 && dims[1] == 143 && dims[2] == 2);
    H5Fclose(fh);
  }
  CHECK(afsim_lsa_dispersion_write(1, pbs, &cfg, "x.txt", &err) == AFSIM_ERR_INPUT);
  const char *titles[2] = {"Pe = 9", "Pe = 15"};
  CHECK(afsim_lsa_dispersion_plot(2, pbs, titles, 2, png, &err) == AFSIM_OK && file_size(png) > 1000);

  /* boundary files */
  double R[3] = {0.5, 1, 2};
  afsim_lsa_boundary b[3];
  afsim_lsa_fit fs, fo;
  afsim_lsa_search s = {.param = AFSIM_LSA_PE, .from = 0, .to = 100, .scan = 100, .tol = 1e-8};
  CHECK(afsim_lsa_continue_boundary(&pbs[0], &s, AFSIM_LSA_R, 3, R, b, &fs, &fo, &err) == AFSIM_OK);
  snprintf(csv, sizeof csv, "%s/lsa_bd_test.csv", test_tmpdir());
  CHECK(afsim_lsa_boundary_write(csv, &cfg, &s, AFSIM_LSA_R, 3, R, b, &fs, &fo, &err) == AFSIM_OK);
  CHECK(count_lines(csv) == 4);
  f = fopen(csv, "r");
  CHECK(fgets(line, sizeof line, f) &&
        !strcmp(line, "R,stable_to_unstable,first_unstable_class,oscillatory_to_stationary\n"));
  double r, su, os;
  char cls[32];
  CHECK(fscanf(f, "%lf,%lf,%31[a-z],%lf", &r, &su, cls, &os) == 4);
  CHECK(r == 0.5 && su == b[0].stable_to_unstable && !strcmp(cls, "oscillatory"));
  CHECK(os == b[0].oscillatory_to_stationary);
  fclose(f);
  snprintf(h5, sizeof h5, "%s/lsa_bd_test.h5", test_tmpdir());
  CHECK(afsim_lsa_boundary_write(h5, &cfg, &s, AFSIM_LSA_R, 3, R, b, &fs, &fo, &err) == AFSIM_OK);
  fh = H5Fopen(h5, H5F_ACC_RDONLY, H5P_DEFAULT);
  CHECK(fh >= 0 && H5Aexists(fh, "fit_oscillatory_to_stationary_slope") > 0);
  if (fh >= 0) H5Fclose(fh);
  snprintf(png, sizeof png, "%s/lsa_bd_test.png", test_tmpdir());
  CHECK(afsim_lsa_boundary_plot(png, &pbs[0], &s, AFSIM_LSA_R, 3, R, b, &fs, &fo, &err) == AFSIM_OK);
  CHECK(file_size(png) > 1000);
  unlink(png);
  CHECK(afsim_lsa_boundary_plot(png, &pbs[0], &s, -1, 1, NULL, b, NULL, NULL, &err) == AFSIM_OK);
  CHECK(file_size(png) > 1000);
}

int main(void) {
  test_phase();
  test_dispersion_and_boundary_files();
  return TEST_SUMMARY();
}
