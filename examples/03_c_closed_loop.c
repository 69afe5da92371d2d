/* A closed loop in plain C through the C API (cdpr/c/cdpr.h): the scenario's controller against
 * the scenario's plant, stepped the way `cdpr simulate` steps them, so that its samples equal
 * simulate's timeseries.csv bit for bit. On a real robot, cdpr_plant_* is replaced by the drives.
 *
 *   03_c_closed_loop SCENARIO.yaml CONTROLLER [SAMPLES.csv]
 *
 * SAMPLES.csv (optional): t, the true pose x..yaw and the tensions tau_1..tau_m of every sample,
 * with 17 significant digits (every double exactly). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "cdpr/c/cdpr.h"

int main(int argc, char** argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: %s SCENARIO.yaml CONTROLLER [SAMPLES.csv]\n", argv[0]);
    return 2;
  }
  char error[512];
  cdpr_controller* controller = NULL;
  cdpr_plant* plant = NULL;
  if (cdpr_controller_create(argv[1], argv[2], &controller, error, sizeof error) != CDPR_OK ||
      cdpr_plant_create(argv[1], &plant, error, sizeof error) != CDPR_OK) {
    fprintf(stderr, "cdpr: %s\n", error);
    cdpr_controller_destroy(controller);
    return 2;
  }
  FILE* samples = NULL;
  if (argc > 3 && (samples = fopen(argv[3], "w")) == NULL) {
    fprintf(stderr, "cdpr: %s: cannot write\n", argv[3]);
    return 1;
  }

  const int m = cdpr_controller_cable_count(controller);
  const double period = cdpr_controller_period(controller);
  const long long last_sample = llround(cdpr_plant_duration(plant) / period);
  double* tensions = malloc(sizeof(double) * (size_t)m);
  cdpr_state state;
  double pose[6];
  int status = cdpr_plant_reset(plant, &state);
  /* Reset with the plant's own first measurement (noise included), as simulate does. */
  if (status == CDPR_OK) status = cdpr_controller_reset(controller, 0.0, &state);
  double max_tension = 0.0;
  long long k = 0;
  for (; status == CDPR_OK && k <= last_sample; ++k) {
    const double t = (double)k * period;
    status = cdpr_plant_measure(plant, t, &state);
    if (status == CDPR_OK) status = cdpr_controller_step_state(controller, t, &state, tensions);
    if (status != CDPR_OK) break;
    cdpr_plant_true_state(plant, pose, NULL);
    if (samples != NULL) {
      fprintf(samples, "%.17g", t);
      for (int i = 0; i < 6; ++i) fprintf(samples, ",%.17g", pose[i]);
      for (int i = 0; i < m; ++i) fprintf(samples, ",%.17g", tensions[i]);
      fputc('\n', samples);
    }
    for (int i = 0; i < m; ++i)
      if (tensions[i] > max_tension) max_tension = tensions[i];
    if (k == last_sample) break;
    status = cdpr_plant_advance(plant, t, tensions);
  }
  if (status != CDPR_OK)
    fprintf(stderr, "cdpr: stopped at sample %lld: %s: %s %s\n", k, cdpr_status_text(status),
            cdpr_controller_last_error(controller), cdpr_plant_last_error(plant));
  else
    printf("cdpr %s, %s: %lld samples at %g s, final pose [%.4f %.4f %.4f], max tension %.0f N\n",
           cdpr_version(), argv[2], last_sample + 1, period, pose[0], pose[1], pose[2],
           max_tension);
  if (samples != NULL) fclose(samples);
  free(tensions);
  cdpr_plant_destroy(plant);
  cdpr_controller_destroy(controller);
  return status == CDPR_OK ? 0 : 1;
}
