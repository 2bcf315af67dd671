#include "field_renderer.h"

#include <algorithm>
#include <cmath>

namespace pose::testing {
namespace {

struct Pt {
  float x, y;
};

// A front-facing person in a 4 x 7.5 cell box; image-left is the person's
// right side, as in the datasets.
const std::vector<Pt> &coco_template() {
  static const std::vector<Pt> t = {
      {2.0f, 0.9f}, {2.0f, 2.0f}, {1.0f, 2.1f}, {0.6f, 3.3f}, {0.4f, 4.5f}, {3.0f, 2.1f},
      {3.4f, 3.3f}, {3.6f, 4.5f}, {1.4f, 4.4f}, {1.3f, 5.7f}, {1.2f, 6.9f}, {2.6f, 4.4f},
      {2.7f, 5.7f}, {2.8f, 6.9f}, {1.6f, 0.5f}, {2.4f, 0.5f}, {1.1f, 0.7f}, {2.9f, 0.7f}};
  return t;
}

std::vector<Pt> model_template(ModelType type) {
  const auto &c = coco_template();
  switch (type) {
    case ModelType::kCoco18:
      return c;
    case ModelType::kBody25: {
      // BODY_25 order: COCO's first 8, MidHip, then the rest shifted by one,
      // then the feet.
      std::vector<Pt> t(c.begin(), c.begin() + 8);
      t.push_back({2.0f, 4.4f});
      t.insert(t.end(), c.begin() + 8, c.end());
      t.at(11).y = 6.6f, t.at(14).y = 6.6f;  // ankles up a bit to leave room for the feet
      const std::vector<Pt> feet = {{3.3f, 7.4f}, {3.7f, 7.0f}, {2.6f, 7.3f},
                                    {0.7f, 7.4f}, {0.3f, 7.0f}, {1.4f, 7.3f}};
      t.insert(t.end(), feet.begin(), feet.end());
      return t;
    }
    case ModelType::kMpi15: {
      std::vector<Pt> t(c.begin() + 1, c.begin() + 14);  // Neck .. LAnkle
      t.insert(t.begin(), Pt{2.0f, 0.7f});               // Head
      t.push_back({2.0f, 3.2f});                         // Chest
      return t;
    }
  }
  return c;
}

}  // namespace

void clip_to_grid(TruthPerson &p, const FieldOptions &o) {
  for (size_t i = 0; i < p.x.size(); ++i) {
    if (p.x[i] < 0 || p.y[i] < 0 || p.x[i] > o.grid_width - 1 || p.y[i] > o.grid_height - 1)
      p.visible[i] = false;
  }
}

TruthPerson template_person(const ModelDef &model, float x0, float y0, float scale, float jitter,
                            std::mt19937 &rng, const FieldOptions &options) {
  std::uniform_real_distribution<float> u(-jitter, jitter);
  TruthPerson p;
  for (const Pt &pt : model_template(model.type)) {
    p.x.push_back(x0 + scale * pt.x + (jitter > 0 ? u(rng) : 0.f));
    p.y.push_back(y0 + scale * pt.y + (jitter > 0 ? u(rng) : 0.f));
    p.visible.push_back(true);
  }
  clip_to_grid(p, options);
  return p;
}

Fields render_fields(const ModelDef &model, const std::vector<TruthPerson> &people,
                     const FieldOptions &o) {
  Fields f;
  f.channels = model.layout.num_channels;
  f.height = o.grid_height;
  f.width = o.grid_width;
  const size_t plane = static_cast<size_t>(f.height) * f.width;
  f.data.assign(plane * f.channels, 0.f);
  auto ch = [&](int c) { return f.data.data() + plane * static_cast<size_t>(c); };

  // Confidence maps (Eq. 6-7): max over people of a Gaussian. The paper writes
  // exp(-d^2 / sigma^2); we use exp(-d^2 / (2 sigma^2)) so sigma is the
  // standard deviation.
  const float two_s2 = 2.f * o.sigma * o.sigma;
  const int reach = static_cast<int>(std::ceil(4 * o.sigma));
  for (int part = 0; part < model.num_parts(); ++part) {
    float *m = ch(model.layout.heatmap_offset + part);
    for (const TruthPerson &p : people) {
      if (!p.visible[static_cast<size_t>(part)]) continue;
      const float px = p.x[static_cast<size_t>(part)], py = p.y[static_cast<size_t>(part)];
      for (int y = std::max(0, static_cast<int>(py) - reach);
           y <= std::min(f.height - 1, static_cast<int>(py) + reach + 1); ++y)
        for (int x = std::max(0, static_cast<int>(px) - reach);
             x <= std::min(f.width - 1, static_cast<int>(px) + reach + 1); ++x) {
          const float d2 = (x - px) * (x - px) + (y - py) * (y - py);
          float &v = m[y * f.width + x];
          v = std::max(v, o.peak_value * std::exp(-d2 / two_s2));
        }
    }
  }
  if (model.layout.background >= 0) {
    float *bg = ch(model.layout.background);
    for (size_t i = 0; i < plane; ++i) {
      float mx = 0;
      for (int part = 0; part < model.num_parts(); ++part)
        mx = std::max(mx, ch(model.layout.heatmap_offset + part)[i]);
      bg[i] = std::max(0.f, 1.f - mx);
    }
  }

  // PAFs (Eq. 8-9): unit vector from part A to part B on cells within
  // limb_width of the segment, averaged over the people whose limb covers the cell.
  std::vector<int> count(plane);
  for (const LimbDef &l : model.limbs) {
    float *mx = ch(model.layout.paf_offset + l.paf_x), *my = ch(model.layout.paf_offset + l.paf_y);
    std::fill(count.begin(), count.end(), 0);
    for (const TruthPerson &p : people) {
      const auto a = static_cast<size_t>(l.part_a), b = static_cast<size_t>(l.part_b);
      if (!p.visible[a] || !p.visible[b]) continue;
      const float ax = p.x[a], ay = p.y[a], dx = p.x[b] - ax, dy = p.y[b] - ay;
      const float len = std::sqrt(dx * dx + dy * dy);
      if (len < 1e-6f) continue;
      const float ux = dx / len, uy = dy / len;
      const int x0 = std::max(0, static_cast<int>(std::floor(std::min(ax, p.x[b]) - o.limb_width)));
      const int x1 =
          std::min(f.width - 1, static_cast<int>(std::ceil(std::max(ax, p.x[b]) + o.limb_width)));
      const int y0 = std::max(0, static_cast<int>(std::floor(std::min(ay, p.y[b]) - o.limb_width)));
      const int y1 =
          std::min(f.height - 1, static_cast<int>(std::ceil(std::max(ay, p.y[b]) + o.limb_width)));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const float t = std::clamp(((x - ax) * ux + (y - ay) * uy) / len, 0.f, 1.f);
          const float ex = x - (ax + t * dx), ey = y - (ay + t * dy);
          if (ex * ex + ey * ey > o.limb_width * o.limb_width) continue;
          const size_t i = static_cast<size_t>(y) * f.width + x;
          mx[i] += o.paf_magnitude * ux;
          my[i] += o.paf_magnitude * uy;
          ++count[i];
        }
    }
    for (size_t i = 0; i < plane; ++i) {
      if (count[i] > 1) {
        mx[i] /= count[i];
        my[i] /= count[i];
      }
    }
  }
  return f;
}

}  // namespace pose::testing
