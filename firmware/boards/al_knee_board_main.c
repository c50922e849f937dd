/* The knee board's program: its configuration (generated from the scenario), then one tick per
 * millisecond -- the host link, the mode's work, the safety checks, the telemetry. */
#include "al_hal.h"
#include "al_knee_program.h"
#include "knee_board_config.h"

static al_knee_program program; /* static: no stack for the states */

int main(void) {
    al_hal_init();
    al_knee_program_init(&program, &al_knee_board_configuration, &al_knee_safety_configuration);
    while (al_hal_running()) {
        al_knee_program_timing(&program, al_hal_wait_for_tick());
        al_knee_program_tick(&program);
    }
    al_hal_report("program ticks", (float)program.program.ticks);
    al_hal_report("run ticks", (float)program.board.ticks);
    al_hal_report("mode", (float)program.program.mode);
    al_hal_report("fault", (float)program.program.fault);
    al_hal_report("knee faults", (float)program.board.knee.fault_count);
    al_hal_report("force-loop faults", (float)program.board.force.fault_count);
    al_hal_report("set point [N]", program.board.set_point_n);
    al_hal_report("current [A]", program.board.current_a);
    return 0;
}
