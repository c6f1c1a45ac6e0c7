#pragma once
/// @file draw.hpp
/// Pictures of a grasp in its contact plane (SVG), for people to look at
/// (docs/cli.md, `concur draw`).

#include "concur/grasp.hpp"
#include "concur/judge.hpp"

#include <string>

namespace concur {

struct draw_options {
  std::string name;         ///< shown in the title (e.g. the record's id); may be empty
  judge_settings settings;  ///< how the judgment behind the picture is computed
};

/// A judgment and its picture.
struct picture {
  judge_result judgment;  ///< judge(g, options.settings)
  /// A self-contained SVG 1.1 document: the contact triangle, the three
  /// sectors (clipped to the view), the concurrent polygon T filled, the
  /// equilibrium polygon T ∩ triangle outlined, the points of every P_ij
  /// coloured by their exact location against S_k, the witness internal
  /// forces and their lines of action when the grasp is force-closure, a
  /// legend and a title with the verdicts.  The plane is drawn
  /// counter-clockwise about K = (r2 - r1) x (r3 - r1), x axis along r2 - r1.
  /// Exactness: the verdicts and locations shown are exact; every coordinate
  /// is a double approximation of exact geometry.
  std::string svg;
};

/// Judges a grasp and draws it.
picture draw(const grasp& g, const draw_options& options = {});

}  // namespace concur
