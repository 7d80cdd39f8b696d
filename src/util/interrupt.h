// interrupt.h: Ctrl-C as a request, not a kill. The first SIGINT sets a flag that long loops poll
// (a render then writes its partial image); a second SIGINT exits at once with status 130.
#pragma once

namespace icvk {

void install_interrupt_handler();  // idempotent
bool interrupt_requested();
void clear_interrupt();  // for tests

}  // namespace icvk
