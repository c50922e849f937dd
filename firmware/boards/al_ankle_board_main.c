/* The ankle board's program: its configuration, then one tick per millisecond. */
#include "al_ankle_board.h"
#include "al_hal.h"
#include "ankle_board_config.h"

static al_ankle_board board;

int main(void) {
    const al_ankle_board_config *config = &al_ankle_board_configuration;
    al_hal_init();
    al_ankle_board_init(&board, config);
    while (al_hal_running()) {
        al_hal_wait_for_tick();
        al_ankle_board_tick(&board, config);
    }
    al_hal_report("ticks", (float)board.ticks);
    al_hal_report("PID faults", (float)board.pid.fault_count);
    al_hal_report("desired pitch [rad]", board.desired_pitch);
    al_hal_report("current 1 [A]", board.current_a[0]);
    al_hal_report("current 2 [A]", board.current_a[1]);
    return 0;
}
