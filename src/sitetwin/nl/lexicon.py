"""The words the rules know beyond the project: construction synonyms and English glue.

Everything project-specific comes from the project itself (``linking``); this is what a site
manager may say *around* those names: "delivering" for *move*, "vacuum" for a suction
gripper, "the task" that names nothing, "conduct" that is not a typo of "conduit".
"""

from __future__ import annotations

from sitetwin.nl.text import canon

__all__ = [
    "CAPABILITY_GENERIC",
    "CAPABILITY_SYNONYMS",
    "DETERMINERS",
    "GAP_WORDS",
    "GENERIC",
    "NOT_TYPOS",
    "PHRASE_END",
    "PREPOSITIONS",
    "STOP",
]


def _set(words: str) -> frozenset[str]:
    return frozenset(words.split())


# Words that join the parts of one name ("installation of the window frame").
GAP_WORDS = frozenset(
    {"the", "a", "an", "of", "s", "this", "that", "these", "those", "our", "its", "their"}
)
# Words that never identify a task on their own ("the task", "the construction site").
GENERIC = frozenset(
    canon(w)
    for w in _set(
        "task job work works activity step phase operation process thing stuff part "
        "construction site project area room building floor level crew team material materials"
    )
)
# English words that look like catalogue words to a fuzzy matcher but are not typos of them.
NOT_TYPOS = _set(
    "conduct conducted conducting point points pointing pointed instead widow widows "
    "maternal hiring firing wiping will well wait water winter mowing hour hours tower "
    "lower power frame fame farming drifting dwelling morning moving brisk thing things "
    "into onto install both boat bath soon room roof rope role robe note vote told "
    "sold cold hold held wall walk talk tall tell sell mind wind kind bind find "
    "fine line mine nine dine wine ware were where there here hire fire wire electrician "
    "electricians plumber plumbers carpenter carpenters operator operators duration "
    "durations during started starting arrival delayed bearing bearings mate mates "
    "charging charger chargers charged charge root roots"
)
PREPOSITIONS = _set(
    "for of to with from by about on at in into than because due owing like during near"
)
DETERMINERS = _set("the a an our its their this that these those my your")
# A noun phrase about a robot ends where its verb starts.
PHRASE_END = _set(
    "is are was were has have had will would can could must should may might went got "
    "broke stopped ran failed died so because but while who which that needs need "
    "arrived arrive arriving joined came come comes"
)
# Capability vocabulary: if a capability's own words meet the trigger words, a site manager
# may call it by any of the phrases.
CAPABILITY_SYNONYMS: tuple[tuple[frozenset[str], tuple[str, ...]], ...] = tuple(
    (frozenset(canon(w) for w in triggers.split()), tuple(phrases.split(",")))
    for triggers, phrases in (
        (
            "payload heavy capacity",
            "heavy,heavy load,heavy loads,heavy lifting,heavy lift,heavy duty,high payload,"
            "high capacity,payload,strong,lifting heavy,big loads,big,large",
        ),
        (
            "precise precision fine",
            "precise,precision,fine,fine movement,delicate,accurate,dexterous,exact",
        ),
        (
            "normal standard regular",
            "normal,standard,regular,ordinary,basic,simple,plain,parallel,plain parallel",
        ),
        ("suction vacuum", "suction,vacuum,suction cup,suction cups,suction based"),
        ("spray sprayer paint", "spray,sprayer,spraying,paint,painting,painter,spray gun"),
        (
            "camera vision inspection",
            "camera,cameras,vision,imaging,inspection,inspect,visual,scanner,scanning",
        ),
        (
            "cargo transport container",
            "cargo,transport,transporting,carry material,carrying material,carries material,"
            "delivery,container,hauling,logistics",
        ),
        ("iaq air", "iaq,air quality,indoor air,air sensor,air sensors,gas sensor"),
    )
)
CAPABILITY_GENERIC = frozenset(
    canon(w)
    for w in _set("high low based type unit system tool device equipment module arm head with and")
)


# Words left out of a name's catalogue words ("Spray plaster *on the* new walls").
STOP = GAP_WORDS | _set("and or for on in at to with from by into onto new all some any each every")
