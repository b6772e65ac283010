#pragma once
// The researcher's study panel (thesis chapter 4, docs/study.md "GUI"): a study file and its seed give the
// counter-balanced schedule (study::schedule), shown run by run with the subject, task, condition and
// repetition; the current run is prepared on the master console (the online panel gets the condition's program,
// its feedback level and amplification included, and writes the session under the run's name); once the console
// has stored it, it is also stored as a recorded session tagged with the run (study, seed, run, subject, task,
// condition, repetition) as `aramis-cli teleop --study --db` tags it, so that `aramis-cli study measures` measures
// it; the run is marked done and the next run becomes current. A MEASURES.csv (from
// `aramis-cli study measures`) is shown in StudyFigures: a box plot per measure by condition, the force
// progression of the table's recorded runs in the store and the completion times per group of the study file.
#include <QWidget>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "aramis/study/measures.hpp"
#include "aramis/study/study_design.hpp"
#include "aramis/teleop/program.hpp"
#include "panels/panel_context.hpp"

class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;
class QTableWidget;
class QVBoxLayout;

namespace aramis::gui {

class BoxPlotWidget;
class StudyFigures;

// Hands a run to the master console: the program, the data-set name, and what to do once it is stored.
using PrepareConsole = std::function<void(const teleop::Program&, const std::string& data_set, RunStored)>;

class StudyPanel : public QWidget {
 public:
  StudyPanel(const PanelContext& context, PrepareConsole prepare, QWidget* parent = nullptr);

  // The study file and seed: the schedule (ConfigError naming file and key on a bad study file).
  void loadStudy(const std::filesystem::path& file, std::uint64_t seed);
  const std::vector<study::ScheduledRun>& runs() const { return runs_; }
  // Index of the current run into runs(); nullopt once every run is done (or before a study is loaded).
  std::optional<std::size_t> currentRun() const { return current_; }
  // The current run's condition merged into `program` (a name or path), handed to the console.
  void prepareCurrentRun(const std::string& program = "two-arms-manual");
  void skipCurrentRun();
  // The recorded session of run i, if any.
  std::optional<storage::Id> sessionOf(std::size_t i) const { return sessions_[i]; }

  void loadMeasures(const std::filesystem::path& file);  // MEASURES.csv; ConfigError naming file and line
  // The figures of `table`, its force progressions from the panel's store (study::forceProgressions).
  void setMeasures(study::MeasureTable table);
  StudyFigures* figures() const { return figures_; }
  BoxPlotWidget* boxPlot() const;

 private:
  void buildUi();
  void fillSchedule();
  void markStored(std::size_t run, storage::Id session);
  void advance();
  void showCurrent();
  void buildForm(QVBoxLayout* layout);
  void buildRun(QVBoxLayout* layout);
  void buildFigures(QVBoxLayout* layout);

  PanelContext context_;
  PrepareConsole prepare_;
  std::optional<study::StudyDesign> design_;
  std::uint64_t seed_ = 1;
  std::vector<study::ScheduledRun> runs_;
  std::vector<std::optional<storage::Id>> sessions_;
  std::vector<bool> skipped_;
  std::optional<std::size_t> current_;

  QLineEdit* study_edit_ = nullptr;
  QSpinBox* seed_box_ = nullptr;
  QTableWidget* table_ = nullptr;
  QLabel* current_label_ = nullptr;
  QPushButton* prepare_button_ = nullptr;
  StudyFigures* figures_ = nullptr;
};

}  // namespace aramis::gui
