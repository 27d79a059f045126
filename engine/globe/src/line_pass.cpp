#include "atmoglobe/globe/line_pass.hpp"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <thread>

#include "atmoglobe/data/netcdf_lock.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/globe/sphere_pass.hpp"

namespace atmo::globe {

LineSet LineSet::build(std::vector<LineVertex> segments) {
  LineSet s;
  s.count_ = int(segments.size());
  if (segments.empty()) return s;
  s.cells_ = LineCells::group(segments);
  s.vertices_ = gl::Buffer::create(segments.size() * sizeof(LineVertex), segments.data());
  s.vao_ = gl::VertexArray::create();
  s.vao_.setVertexBuffer(0, s.vertices_, sizeof(LineVertex));
  s.vao_.setFloatAttribute(0, 0, 3, offsetof(LineVertex, up));
  s.vao_.setFloatAttribute(1, 0, 1, offsetof(LineVertex, height));
  return s;
}

struct LineLevels::Worker {
  std::vector<CellSegments> read;  // a copy of the levels' readers
  std::mutex mutex;
  std::condition_variable wake;
  std::deque<std::pair<std::size_t, int>> queue;
  std::set<std::pair<std::size_t, int>> asked;  // queued or being read
  std::map<std::pair<std::size_t, int>, std::vector<LineVertex>> done;
  bool stop = false;
  std::thread thread;

  void run() {
    data::quietNetcdfThread();  // GSHHG's files are netCDF-4
    std::unique_lock lock(mutex);
    for (;;) {
      wake.wait(lock, [this] { return stop || !queue.empty(); });
      if (stop) return;
      const auto key = queue.front();
      queue.pop_front();
      lock.unlock();
      std::vector<LineVertex> segments = read[key.first](key.second);
      // Only the cell's own segments: a neighbour's read of the same bins draws the others.
      std::vector<LineVertex> own;
      for (std::size_t v = 0; v + 1 < segments.size(); v += 2)
        if (LineCells::cellOf(segments[v].up, segments[v + 1].up) == key.second)
          own.insert(own.end(), {segments[v], segments[v + 1]});
      lock.lock();
      done[key] = std::move(own);
      wake.notify_all();
    }
  }
};

LineLevels::LineLevels() = default;

LineLevels::~LineLevels() {
  if (!worker_) return;
  {
    std::lock_guard lock(worker_->mutex);
    worker_->stop = true;
  }
  worker_->wake.notify_all();
  worker_->thread.join();
}

void LineLevels::add(double toleranceMeters, LineSet set) {
  tolerances_.push_back(toleranceMeters);
  sets_.push_back(std::move(set));
  read_.emplace_back();  // built, not streamed
}

void LineLevels::addStreamed(double toleranceMeters, CellSegments read) {
  tolerances_.push_back(toleranceMeters);
  sets_.emplace_back();
  read_.push_back(std::move(read));
}

const LineSet* LineLevels::candidates() const {
  for (std::size_t i = 0; i < sets_.size(); ++i)
    if (!read_[i]) return &sets_[i];
  return nullptr;
}

const LineSet* LineLevels::cell(std::size_t i, int cell, bool wait) const {
  const std::pair<std::size_t, int> key{i, cell};
  if (auto it = cells_.find(key); it != cells_.end()) {
    it->second.used = ++clock_;
    return &it->second.set;
  }
  if (!worker_) {
    auto& self = const_cast<LineLevels&>(*this);  // the worker starts with the first read
    self.worker_ = std::make_unique<Worker>();
    self.worker_->read = read_;
    self.worker_->thread = std::thread([w = self.worker_.get()] { w->run(); });
  }
  Worker& w = *worker_;
  std::unique_lock lock(w.mutex);
  if (!w.done.count(key) && w.asked.insert(key).second) {
    w.queue.push_back(key);
    w.wake.notify_all();
  }
  if (wait) w.wake.wait(lock, [&] { return w.done.count(key) > 0; });
  auto found = w.done.find(key);
  if (found == w.done.end()) return nullptr;
  std::vector<LineVertex> segments = std::move(found->second);
  w.done.erase(found);
  w.asked.erase(key);
  lock.unlock();
  Cached& c = cells_[key];
  c.set = LineSet::build(std::move(segments));
  c.used = ++clock_;
  if (cells_.size() > kStreamedCells) {  // the cell drawn longest ago goes
    auto oldest = cells_.begin();
    for (auto it = cells_.begin(); it != cells_.end(); ++it)
      if (it->second.used < oldest->second.used) oldest = it;
    cells_.erase(oldest);
  }
  // The one just built is the newest, never the one erased.
  return &cells_.at(key).set;
}

void LineLevels::beginFrame() const {
  if (!worker_) return;
  std::lock_guard lock(worker_->mutex);
  for (const auto& key : worker_->queue) worker_->asked.erase(key);
  worker_->queue.clear();
}

std::size_t LineLevels::pending() const {
  if (!worker_) return 0;
  std::lock_guard lock(worker_->mutex);
  return worker_->asked.size();
}

double LineLevels::maxHeightMeters() const {
  double h = 0.0;
  for (const LineSet& s : sets_) h = std::max(h, s.cells().maxHeightMeters());
  for (const auto& [key, c] : cells_) h = std::max(h, c.set.cells().maxHeightMeters());
  return h;
}

int LinePass::drawStreamed(const LineLevels& lines, std::size_t level, const ViewCuller& culler,
                           double exaggeration, const glm::dvec3& eye, double pixelsPerRadian,
                           bool wait, std::set<int>& deferred) {
  const LineSet* candidates = lines.candidates();
  if (!candidates) return 0;
  int drawn = 0;
  for (const LineCells::Cell& c : candidates->cells().cells()) {
    if (c.count == 0 || !LineCells::visible(c, culler, exaggeration) ||
        lineLevelOf(lines.tolerances(), c.index, eye, pixelsPerRadian) != level)
      continue;
    const LineSet* set = lines.cell(level, c.index, wait);
    if (set == nullptr) {
      deferred.insert(c.index);
      continue;
    }
    if (set->empty()) continue;
    set->vao_.multiDraw(gl::Primitive::Lines, std::vector<int>{0}, std::vector<int>{set->vertexCount()});
    drawn += set->vertexCount() / 2;
  }
  return drawn;
}

Result<LinePass> LinePass::create(const gl::ShaderLibrary& shaders) {
  auto program = shaders.graphicsWithGeometry("overlay_lines.vert", "overlay_lines.geom",
                                              "overlay_lines.frag");
  if (!program) return program.error();
  LinePass pass;
  pass.program_ = std::move(program.value());
  return pass;
}

int LinePass::draw(gl::Device& device, const frame::CameraBlock& cameraBlock,
                   const geo::Camera& camera, const ViewCuller& culler, const LineLevels& lines,
                   double exaggeration, const LineStyle& style, double biasPx,
                   std::vector<int>* perLevel, bool waitForCells) {
  if (lines.empty()) return 0;
  lines.beginFrame();
  // Depth-tested, not written: crossing lines and their fringes blend instead of cutting
  // each other.
  device.state().apply(
      {gl::DepthTest::GreaterEqual, false, gl::Blend::PremultipliedOverFirst, gl::Cull::Off});
  program_.use();
  cameraBlock.bind();
  program_.set("uExaggeration", float(exaggeration));
  program_.set("uHalfWidthPx", 0.5f * style.widthPx);
  program_.set("uColor", style.colorLinear);
  program_.set("uOpacity", style.opacity);
  program_.set("uBiasPx", float(biasPx));
  const glm::dvec3 eye = camera.positionMeters();
  const double pixelsPerRadian =
      0.5 * double(camera.heightPx()) / std::tan(0.5 * camera.verticalFovRadians());
  int drawn = 0;
  if (perLevel) perLevel->assign(lines.size(), 0);
  std::set<int> deferred;  // cells of a streamed level still being read
  for (std::size_t level = 0; level < lines.size(); ++level) {
    if (lines.streamed(level)) {
      const int n = drawStreamed(lines, level, culler, exaggeration, eye, pixelsPerRadian,
                                 waitForCells, deferred);
      drawn += n;
      if (perLevel) (*perLevel)[level] = n;
      continue;
    }
    const LineSet& set = lines.level(level);
    if (set.empty()) continue;
    const auto ranges = set.cells().visibleRanges(culler, exaggeration, [&](int cell) {
      return lineLevelOf(lines.tolerances(), cell, eye, pixelsPerRadian) == level ||
             deferred.count(cell) > 0;
    });
    deferred.clear();  // drawn here, the finest built level
    std::vector<int> firsts, counts;
    for (const auto& [first, count] : ranges) {
      firsts.push_back(first);
      counts.push_back(count);
      drawn += count / 2;
      if (perLevel) (*perLevel)[level] += count / 2;
    }
    set.vao_.multiDraw(gl::Primitive::Lines, firsts, counts);
  }
  return drawn;
}

}  // namespace atmo::globe
