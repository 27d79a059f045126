#include "atmoglobe/gl/timer.hpp"

#include <cassert>
#include <cstdint>

#include "gl_internal.hpp"

namespace atmo::gl {

PassTimer::PassTimer() = default;

void PassTimer::beginFrame() {
  FrameSlot& slot = slots_[current_];
  if (slot.pending) collect(slot, true);  // a slot comes round again only after kSlots frames
  slot.used = 0;
}

void PassTimer::beginPass(const std::string& pass) {
  FrameSlot& slot = slots_[current_];
  if (slot.used == slot.queries.size()) {
    Query q;
    GLuint names[2] = {0, 0};
    glCreateQueries(GL_TIMESTAMP, 2, names);
    q.begin = Object<QueryTraits>(names[0]);
    q.end = Object<QueryTraits>(names[1]);
    slot.queries.push_back(std::move(q));
  }
  Query& q = slot.queries[slot.used];
  q.pass = pass;
  glQueryCounter(q.begin.name(), GL_TIMESTAMP);
}

void PassTimer::endPass() {
  FrameSlot& slot = slots_[current_];
  assert(slot.used < slot.queries.size());
  glQueryCounter(slot.queries[slot.used].end.name(), GL_TIMESTAMP);
  ++slot.used;
}

void PassTimer::endFrame() {
  slots_[current_].pending = true;
  lastEnded_ = current_;
  current_ = (current_ + 1) % kSlots;
}

bool PassTimer::collect(FrameSlot& slot, bool wait) {
  if (slot.used > 0 && !wait) {
    GLint available = 0;
    glGetQueryObjectiv(slot.queries[slot.used - 1].end.name(), GL_QUERY_RESULT_AVAILABLE,
                       &available);
    if (available == 0) return false;
  }
  latest_.clear();
  for (std::size_t i = 0; i < slot.used; ++i) {
    GLuint64 t0 = 0, t1 = 0;
    glGetQueryObjectui64v(slot.queries[i].begin.name(), GL_QUERY_RESULT, &t0);
    glGetQueryObjectui64v(slot.queries[i].end.name(), GL_QUERY_RESULT, &t1);
    latest_.push_back({slot.queries[i].pass, double(t1 - t0) * 1e-6});
  }
  slot.pending = false;
  return true;
}

const std::vector<PassTime>& PassTimer::latest() {
  // Oldest pending first, so the newest available frame ends up in latest_.
  for (std::size_t k = 1; k <= kSlots; ++k) {
    FrameSlot& slot = slots_[(current_ + k) % kSlots];
    if (slot.pending && !collect(slot, false)) break;
  }
  return latest_;
}

const std::vector<PassTime>& PassTimer::waitLast() {
  assert(lastEnded_ < kSlots);
  for (std::size_t k = 1; k <= kSlots; ++k) {
    FrameSlot& slot = slots_[(current_ + k) % kSlots];
    if (slot.pending) collect(slot, true);
  }
  return latest_;
}

}  // namespace atmo::gl
