// The scripted input of --screenshot: a fixed sequence of SDL events, pushed into SDL's
// queue before given frames, so a test exercises the same handle_event path as a user.
#pragma once

namespace facet::viewer {

// Pushes the events scripted for frame `frame` (0-based) with SDL_PushEvent. The script,
// one step a frame: 1: key G (Gouraud); 2: key ] (next divs); 3: left drag (+40, +12) px
// (orbit); 4: key Right (orbit 5 degrees); 5: right drag (-80, +40) px (the light moves);
// 6: key P (Phong). Frames from 7 on get nothing. Returns false when SDL refused an event.
bool push_scripted_events(int frame);

// Frames the script needs to play out completely.
constexpr int kScriptFrames = 7;

}  // namespace facet::viewer
