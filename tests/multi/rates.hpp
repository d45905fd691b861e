// Grouping rates of an association against a synthetic scene's truth.
#pragma once

#include <cstdio>
#include <map>
#include <vector>

#include "core/multi/associate.hpp"
#include "scene.hpp"

namespace scene {

struct Rates {
  long people = 0, pure = 0;           // predicted people with a real detection; of them, every detection from one actor
  long ghosts = 0;                     // predicted people made of false detections only
  long actor_frames = 0, found = 0;    // actors seen in >= 2 views; of them, someone's majority
  long whole = 0, whole_right = 0;     // whole detections of actors; of them, with their actor's person
  long parts = 0, parts_right = 0;     // fragments and duplicates; of them, with their actor's person
  long false_dets = 0, false_used = 0; // false detections; of them, put in a real person

  double purity() const { return people ? static_cast<double>(pure) / people : 1.0; }
  double found_rate() const { return actor_frames ? static_cast<double>(found) / actor_frames : 1.0; }
  double recall() const { return whole ? static_cast<double>(whole_right) / whole : 1.0; }
  double part_recall() const { return parts ? static_cast<double>(parts_right) / parts : 1.0; }
  double false_rate() const { return false_dets ? static_cast<double>(false_used) / false_dets : 0.0; }
  void print(const char* name) const {
    std::printf("%s: %ld ghosts, purity %.4f (%ld people), found %.4f (%ld), whole %.4f (%ld), parts %.4f (%ld), false used %.4f (%ld)\n",
                name, ghosts, purity(), people, found_rate(), actor_frames, recall(), whole, part_recall(), parts, false_rate(),
                false_dets);
  }

  // Adds one frame: people and person_of as Associator::run gave them.
  void add(const Frame& f, const std::vector<mvfit::multi::Person>& ppl, const std::vector<int>& person_of) {
    std::vector<std::map<int, int>> votes(ppl.size());
    for (size_t d = 0; d < person_of.size(); ++d)
      if (person_of[d] >= 0) votes[static_cast<size_t>(person_of[d])][f.truth[d]]++;
    std::map<int, int> person_of_actor, best;  // actor -> the person most of whose detections are its
    std::vector<char> ghost(ppl.size(), 0);
    for (size_t i = 0; i < ppl.size(); ++i) {
      if (votes[i].size() == 1 && votes[i].begin()->first < 0) {
        ghosts++;
        ghost[i] = 1;
        continue;
      }
      people++;
      pure += votes[i].size() == 1;
      int a = -1, n = 0;
      for (auto [x, c] : votes[i])
        if (c > n) a = x, n = c;
      if (a >= 0 && n > best[a]) best[a] = n, person_of_actor[a] = static_cast<int>(i);
    }
    std::map<int, std::vector<char>> views;  // actor -> the views it was detected in
    size_t d = 0;
    for (size_t v = 0; v < f.counts.size(); ++v)
      for (size_t j = 0; j < f.counts[v]; ++j, ++d)
        if (f.truth[d] >= 0) {
          auto& vs = views[f.truth[d]];
          vs.resize(f.counts.size());
          vs[v] = 1;
        }
    std::map<int, bool> seen2;  // detected in two views or more: associable
    for (auto& [a, vs] : views) {
      int n = 0;
      for (char c : vs) n += c;
      seen2[a] = n >= 2;
      if (n < 2) continue;
      actor_frames++;
      found += person_of_actor.count(a) > 0;
    }
    for (d = 0; d < f.truth.size(); ++d) {
      const int a = f.truth[d];
      if (a < 0) {
        false_dets++;
        false_used += person_of[d] >= 0 && !ghost[static_cast<size_t>(person_of[d])];
        continue;
      }
      if (!seen2[a]) continue;
      const bool right = person_of_actor.count(a) && person_of[d] == person_of_actor[a];
      if (f.part[d] == 0) whole++, whole_right += right;
      else parts++, parts_right += right;
    }
  }
};

}  // namespace scene
