/* The knee board's program: its configuration (generated from the scenario), then one tick per
 * millisecond until the host stops it. */
#include "al_hal.h"
#include "al_knee_board.h"
#include "knee_board_config.h"

static al_knee_board board; /* static: no stack for the states */

int main(void) {
    const al_knee_board_config *config = &al_knee_board_configuration;
    al_hal_init();
    al_knee_board_init(&board, config, (float)al_hal_relayed_ankle_counts(),
                       (float)al_hal_knee_encoder_counts());
    while (al_hal_running()) {
        al_hal_wait_for_tick();
        al_knee_board_tick(&board, config);
    }
    al_hal_report("ticks", (float)board.ticks);
    al_hal_report("knee faults", (float)board.knee.fault_count);
    al_hal_report("force-loop faults", (float)board.force.fault_count);
    al_hal_report("set point [N]", board.set_point_n);
    al_hal_report("current [A]", board.current_a);
    return 0;
}
