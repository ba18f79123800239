// "Store: …" — which joints Store, Insert, Capture and Update write (partial poses): every joint,
// the stiff joints only (the chains being posed by hand are limp, the others are held stiff; or
// the other way round: whatever is stiff is what the pose is about), or chosen chains. A new pose
// leaves the other joints unset (playback holds them where they are); Update leaves them as the
// pose had them. The button keeps the Document's store mask up to date.
#pragma once

#include <QStringList>
#include <QToolButton>

namespace kme::editor {

class Document;
class RobotLink;

class StoreScopeButton final : public QToolButton {
  Q_OBJECT
 public:
  enum class Scope { all, stiff, chains };
  StoreScopeButton(Document* document, RobotLink* link, QWidget* parent = nullptr);
  Scope scope() const { return scope_; }
  QStringList chosenChains() const { return chains_; }
  void setScope(Scope scope);
  void setChosenChains(const QStringList& chains);  // also switches to Scope::chains

 private:
  void fillMenu();
  void refresh();  // the mask, the text

  Document* document_;
  RobotLink* link_;
  Scope scope_ = Scope::all;
  QStringList chains_;
};

}  // namespace kme::editor
