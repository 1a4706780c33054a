// The terminal face on ncurses: open() checks that the terminal is one to drive before taking it, draw()
// paints the frame of the grid, the grid, the panel and the legend with one erase and one refresh (ncurses
// sends only what changed: no flicker), poll() reads keys without waiting. The terminal is given back by
// the owner of the screen (Screen), on every path out, failures included.
#include "pursuit/view/terminal.hpp"

#include <curses.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>

#include "terminal_grid.hpp"
#include "terminal_layout.hpp"
#include "terminal_panel.hpp"
#include "terminal_probe.hpp"

namespace pursuit::view {

namespace {

std::atomic<bool> g_open{false};  // one view at a time: ncurses has one current screen

// The ncurses screen and the terminal it reads keys from (when not stdin): the terminal's modes back as
// they were (cursor shown, endwin) when it goes.
struct Screen {
  Screen() = default;
  Screen(const Screen&) = delete;
  Screen& operator=(const Screen&) = delete;
  ~Screen() {
    if (screen != nullptr) {
      set_term(screen);
      curs_set(cursor == 2 ? 2 : 1);
      endwin();
      delscreen(screen);
    }
    if (keys != nullptr) std::fclose(keys);
    g_open = false;
  }
  SCREEN* screen = nullptr;
  FILE* keys = nullptr;  // /dev/tty, opened when stdin is not a terminal
  int cursor = ERR;  // the cursor's visibility before the view hid it (ERR: not known, shown normally after)
};

constexpr short kEvaderColours[] = {COLOR_RED,  COLOR_GREEN,   COLOR_YELLOW,
                                    COLOR_BLUE, COLOR_MAGENTA, COLOR_CYAN};
constexpr int kColourCount = 6;
constexpr short kGreyPair = kColourCount + 1;  // spare pursuers, walls, trails of no group

// A colour pair per evader colour and one grey, on the terminal's own background where it allows.
bool startColours() {
  const char* no_color = std::getenv("NO_COLOR");
  if ((no_color != nullptr && *no_color != '\0') || !has_colors() || start_color() == ERR) return false;
  if (COLOR_PAIRS <= kGreyPair) return false;
  const short background = use_default_colors() == OK ? -1 : COLOR_BLACK;
  for (int k = 0; k < kColourCount; ++k) init_pair(static_cast<short>(k + 1), kEvaderColours[k], background);
  init_pair(kGreyPair, COLOR_WHITE, background);
  return true;
}

// The modes of the face: keys one by one without echo or waiting, function keys decoded, no cursor.
Status takeModes(Screen& screen) {
  if (cbreak() == ERR || noecho() == ERR || nodelay(stdscr, TRUE) == ERR || keypad(stdscr, TRUE) == ERR)
    return Error{"the terminal would not take the view's input modes (cbreak, noecho, keypad)"};
  intrflush(stdscr, FALSE);
  set_escdelay(25);             // Esc quits without the default second of waiting for an escape sequence
  screen.cursor = curs_set(0);  // not every terminal can hide it; no error then
  return {};
}

Key keyOf(int c) {
  switch (c) {
    case 'q':
    case 'Q':
    case 27:
      return Key::kQuit;
    case ' ':
      return Key::kPause;
    case 'n':
    case 'N':
    case KEY_RIGHT:
      return Key::kStep;
    case '+':
    case '=':
      return Key::kFaster;
    case '-':
    case '_':
      return Key::kSlower;
    default:
      return Key::kNone;
  }
}

class CursesView final : public TerminalView {
 public:
  CursesView(std::unique_ptr<Screen> screen, bool controls, bool colours)
      : screen_(std::move(screen)), controls_(controls), colours_(colours) {}

  void draw(const RunModel& model) override {
    int rows = 0, cols = 0;
    getmaxyx(stdscr, rows, cols);
    if (!dirty_ && model.version() == drawn_version_ && rows == drawn_rows_ && cols == drawn_cols_) return;
    palette_.learn(model);
    const auto& run = model.run();
    const term::Layout l = term::layoutFor(cols, rows, run ? run->width : 0, run ? run->height : 0);
    erase();
    if (l.too_small)
      paintTooSmall(l);
    else
      paint(model, l);
    refresh();
    dirty_ = false;
    drawn_version_ = model.version();
    drawn_rows_ = rows;
    drawn_cols_ = cols;
  }

  Key poll() override {
    for (int c = getch(); c != ERR; c = getch()) {
      if (c == KEY_RESIZE) {  // ncurses has resized stdscr; the next draw paints it anew
        dirty_ = true;
        clearok(curscr, TRUE);
        continue;
      }
      if (Key k = keyOf(c); k != Key::kNone) return k;
    }
    return Key::kNone;
  }

  void showPlayback(const std::string& text) override {
    if (text == playback_) return;
    playback_ = text;
    dirty_ = true;
  }

 private:
  void paint(const RunModel& model, const term::Layout& l);
  void paintFrame(const term::Layout& l);
  void paintTooSmall(const term::Layout& l);
  chtype attrOf(const term::Glyph& g) const;
  chtype colourOf(int k) const { return colours_ && k >= 0 ? COLOR_PAIR(1 + k % kColourCount) : 0; }

  std::unique_ptr<Screen> screen_;
  bool controls_;
  bool colours_;
  bool dirty_ = true;
  std::uint64_t drawn_version_ = 0;
  int drawn_rows_ = -1, drawn_cols_ = -1;
  std::string playback_;
  term::Palette palette_;
};

chtype CursesView::attrOf(const term::Glyph& g) const {
  const chtype grey = colours_ ? COLOR_PAIR(kGreyPair) : 0;
  const chtype own = g.colour >= 0 ? colourOf(g.colour) : grey;
  switch (g.mark) {
    case term::Mark::kEvader:
      return own | A_BOLD | (colours_ ? A_REVERSE : 0);
    case term::Mark::kPursuer:
      return own | A_BOLD;
    case term::Mark::kCapture:
      return own | A_BOLD;
    case term::Mark::kSpare:
      return grey;
    case term::Mark::kTrail:
      return own | A_DIM;
    case term::Mark::kWall:
    case term::Mark::kPartWall:
      return grey | A_DIM;
    case term::Mark::kFree:
      return 0;
  }
  return 0;
}

// ASCII, not the line-drawing set: it reads the same on every terminal and in a terminal's text capture.
void CursesView::paintFrame(const term::Layout& l) {
  const int right = l.grid_x + l.grid_cols, bottom = l.grid_y + l.grid_rows;
  for (int y : {0, bottom}) {
    mvaddch(y, 0, '+');
    mvhline(y, 1, '-', l.grid_cols);
    mvaddch(y, right, '+');
  }
  mvvline(1, 0, '|', l.grid_rows);
  mvvline(1, right, '|', l.grid_rows);
}

void CursesView::paint(const RunModel& model, const term::Layout& l) {
  paintFrame(l);
  const std::vector<term::Glyph> glyphs = term::gridGlyphs(model, palette_, l);
  if (glyphs.empty()) mvaddnstr(l.grid_y, l.grid_x, "waiting for the map", l.grid_cols);
  for (int y = 0; y < l.grid_rows && !glyphs.empty(); ++y)
    for (int x = 0; x < l.grid_cols; ++x) {
      const term::Glyph& g = glyphs[static_cast<std::size_t>(y * l.grid_cols + x)];
      if (g.mark != term::Mark::kFree)
        mvaddch(l.grid_y + y, l.grid_x + x, static_cast<chtype>(g.ch) | attrOf(g));
    }
  const std::vector<term::PanelLine> lines = term::panelLines(model, palette_, l, {controls_, playback_});
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const chtype attr = colourOf(lines[i].colour) | (lines[i].bold || lines[i].colour >= 0 ? A_BOLD : 0);
    attrset(attr);
    mvaddnstr(static_cast<int>(i), l.panel_x, lines[i].text.c_str(), l.panel_w);
  }
  attrset(A_NORMAL);
  // The last cell of the last row stays empty: writing there would scroll some terminals.
  mvaddnstr(l.legend_y, 0, term::legendLine(palette_, l.cols - 1).c_str(), l.cols - 1);
}

void CursesView::paintTooSmall(const term::Layout& l) {
  const int width = l.cols - 1;  // the last column of the last row stays empty
  char need[32], have[32];
  std::snprintf(need, sizeof need, "need %dx%d", term::kMinCols, term::kMinRows);
  std::snprintf(have, sizeof have, "have %dx%d", l.cols, l.rows);
  const char* lines[] = {"terminal too small", need, have};
  for (int i = 0; i < 3 && i < l.rows && width > 0; ++i) mvaddnstr(i, 0, lines[i], width);
}

}  // namespace

Result<std::unique_ptr<TerminalView>> TerminalView::open(bool controls) {
  if (isatty(STDOUT_FILENO) == 0) return Error{"the terminal view needs a terminal: stdout is not one"};
  if (Status probe = term::probeTerminal(STDOUT_FILENO); !probe) return probe.error();
  if (g_open.exchange(true)) return Error{"a terminal view is open already"};
  auto screen = std::make_unique<Screen>();  // from here on, gives the terminal back on every return
  FILE* keys = stdin;
  if (isatty(STDIN_FILENO) == 0) {
    screen->keys = std::fopen("/dev/tty", "r");
    if (screen->keys == nullptr)
      return Error{
          "the terminal view reads keys from a terminal: stdin is not one and /dev/tty cannot be opened"};
    keys = screen->keys;
  }
  std::fflush(stdout);
  screen->screen = newterm(nullptr, stdout, keys);
  if (screen->screen == nullptr) return Error{"ncurses could not take the terminal (newterm failed)"};
  if (Status modes = takeModes(*screen); !modes) return modes.error();
  const bool colours = startColours();
  return std::unique_ptr<TerminalView>(new CursesView(std::move(screen), controls, colours));
}

}  // namespace pursuit::view
