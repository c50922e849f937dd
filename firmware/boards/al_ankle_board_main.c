/* The ankle board's program: its configuration, then one tick per millisecond. */
#include "al_ankle_program.h"
#include "al_hal.h"
#include "ankle_board_config.h"

static al_ankle_program program;

int main(void) {
    al_hal_init();
    al_ankle_program_init(&program, &al_ankle_board_configuration,
                          &al_ankle_safety_configuration);
    while (al_hal_running()) {
        al_ankle_program_timing(&program, al_hal_wait_for_tick());
        al_ankle_program_tick(&program);
    }
    al_hal_report("program ticks", (float)program.program.ticks);
    al_hal_report("run ticks", (float)program.board.ticks);
    al_hal_report("mode", (float)program.program.mode);
    al_hal_report("fault", (float)program.program.fault);
    al_hal_report("PID faults", (float)program.board.pid.fault_count);
    al_hal_report("desired pitch [rad]", program.board.desired_pitch);
    al_hal_report("current 1 [A]", program.board.current_a[0]);
    al_hal_report("current 2 [A]", program.board.current_a[1]);
    return 0;
}
