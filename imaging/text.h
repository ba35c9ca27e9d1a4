// Text on a Canvas: UTF-8 strings set in DejaVu Sans (Debian fonts-dejavu-core) with
// stb_truetype, anti-aliased, kerned, at sub-pixel positions, horizontal or rotated a quarter
// turn (reading upwards, for y-axis labels), aligned to a point. Without the font files the
// pictures are still drawn, with no text, and Font::available() says so.
//
// Example:
//   const Font& font = Font::regular();
//   TextStyle s;
//   s.size = 14;
//   s.h = HAlign::Centre;
//   font.draw(canvas, 450, 30, "fill ratio δ", s);     // centred on x = 450, baseline y = 30
//   s.vertical = true;
//   s.v = VAlign::Top;
//   font.draw(canvas, 8, 300, "height h (mm)", s);     // reads upwards, glyph tops at x = 8
//   double w = font.width("0.25", 14);                 // pixels
#pragma once

#include <memory>
#include <string>

#include "imaging/canvas.h"

namespace sdfdem {

/// Where the anchor point lies along the text (horizontal text: left, centre, right).
enum class HAlign { Left, Centre, Right };
/// Where the anchor point lies across the text: the baseline, the top of the tallest glyphs,
/// the middle of the digits (for tick labels next to a tick), or the bottom of descenders.
enum class VAlign { Baseline, Top, Middle, Bottom };

struct TextStyle {
    double size = 14;  ///< pixel height of the font (ascent + descent)
    Rgb colour = kBlack;
    HAlign h = HAlign::Left;
    VAlign v = VAlign::Baseline;
    /// Rotated 90° counter-clockwise (reads bottom to top). The alignments keep their meaning
    /// in the text's own frame: HAlign::Left puts the start of the text at the anchor (the
    /// text runs upwards from it), VAlign::Top puts the top of the glyphs (their left side on
    /// the canvas) at the anchor.
    bool vertical = false;
};

class Font {
  public:
    /// DejaVu Sans and DejaVu Sans Bold, loaded once (thread-safe) and shared.
    static const Font& regular();
    static const Font& bold();

    ~Font();
    Font(const Font&) = delete;
    Font& operator=(const Font&) = delete;

    /// False when the font file was not found; drawing then does nothing and widths are
    /// estimated so that layouts stay sensible.
    bool available() const;

    /// Advance width of the text in pixels at this size.
    double width(const std::string& utf8, double size) const;
    /// Distance from the baseline up to the top of the tallest glyphs (pixels, > 0).
    double ascent(double size) const;
    /// Distance from the baseline down to the bottom of descenders (pixels, > 0).
    double descent(double size) const;
    /// Height of the digits above the baseline (pixels): what VAlign::Middle centres.
    double digitHeight(double size) const;

    /// Draws the text anchored at (x, y) in canvas pixels.
    void draw(Canvas& canvas, double x, double y, const std::string& utf8,
              const TextStyle& style) const;

  private:
    struct Impl;
    explicit Font(const char* fileName);
    std::unique_ptr<Impl> impl_;
};

/// Replaces ASCII '-' by the typographic minus sign U+2212, as numbers in figures are set.
std::string withMinusSign(std::string text);

}  // namespace sdfdem
