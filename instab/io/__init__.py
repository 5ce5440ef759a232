"""Files that outlive a run: atomic writes (:mod:`.atomic`) and the resumable sweep store (:mod:`.store`)."""
