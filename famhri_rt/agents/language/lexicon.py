"""The closed word classes of the embedded command grammar.

What a grammar can list is listed here: function words, pronouns, deictic
places, prepositions by role, verbs by intent, directions, liquids, and the
nouns of the simulated scenes' categories with their common synonyms. What it
cannot list (an unknown noun, a clause without a known verb) goes to the
sentence embeddings (:mod:`.grounding`, :mod:`.intents`).

All words are lower case, as :func:`famhri_rt.gaze.words.clean_word` leaves them once folded.
"""

from __future__ import annotations

#: Nouns of each known category (singular and plural; multi-word names by their last word, see COMPOUNDS).
CATEGORY_NOUNS: dict[str, frozenset[str]] = {
    "cup": frozenset("cup cups mug mugs glass glasses tumbler tumblers beaker beakers teacup teacups jug jugs "
                     "pitcher pitchers container containers".split()),
    "fruit": frozenset("fruit fruits mango mangos mangoes apple apples pear pears peach peaches orange oranges "
                       "banana bananas kiwi kiwis lemon lemons lime limes plum plums apricot apricots nectarine "
                       "nectarines pomegranate pomegranates papaya papayas pitaya pitayas dragonfruit dragonfruits "
                       "avocado avocados grapefruit grapefruits guava guavas lychee lychees passionfruit persimmon "
                       "persimmons quince tangerine tangerines mandarin mandarins melon melons coconut coconuts "
                       "fig figs durian rambutan starfruit".split()),
    "plate": frozenset("plate plates dish dishes saucer saucers platter platters tray trays".split()),
    "pawn": frozenset("pawn pawns piece pieces figure figures figurine figurines chessman chessmen token tokens".split()),
}

#: Two-word names whose last word alone would ground elsewhere or nowhere: (first, last) -> category.
COMPOUNDS: dict[tuple[str, str], str] = {
    ("dragon", "fruit"): "fruit", ("passion", "fruit"): "fruit", ("star", "fruit"): "fruit",
    ("chess", "piece"): "pawn", ("chess", "pieces"): "pawn", ("game", "piece"): "pawn",
    ("coffee", "cup"): "cup", ("wine", "glass"): "cup", ("paper", "plate"): "plate",
}

#: Plural nouns: their own forms (the rest end in -s/-es).
IRREGULAR_PLURALS = frozenset({"chessmen", "fruit"})

#: Nouns that name a place, not an object ("put it on that spot").
PLACE_NOUNS = frozenset("spot spots place places position positions location locations area corner side".split())

#: The table (a position when it is where something goes).
TABLE_NOUNS = frozenset({"table", "desk", "counter", "tabletop", "surface"})

#: Liquids a cup holds: "some cream from the cup on it" means pouring the cup.
LIQUIDS = frozenset("cream milk water juice coffee tea sauce honey syrup yogurt yoghurt soup dressing oil wine "
                    "liquid drink chocolate custard".split())

#: Nouns that are never a target (the people, the robot, units, meals).
NON_TARGETS = frozenset("robot arm gripper hand hands fingers me you i we us somebody someone person thing things "
                        "bit way time moment something anything everything degrees degree dessert snack lunch dinner "
                        "breakfast meal food treat day".split())

#: Amounts of a liquid ("a splash from this one"): with a source they make a pour.
POUR_AMOUNTS = frozenset("splash drop dash glug drizzle spot dollop drip trickle bit".split())

#: Words after a copula that judge a situation, not point at an object ("that is done", "that would be nice").
EVALUATIVE = frozenset("done finished over fine ok okay enough great nice good lovely perfect amazing wonderful "
                       "brilliant fantastic kind".split())

#: Nouns of amount before "of" ("a piece of fruit", "a couple of cups"): never the head of a mention.
QUANTIFIERS = frozenset("piece pieces bit bits slice slices kind sort type couple pair lot lots drop splash dash "
                        "spoonful bunch".split())

#: Verbs whose object "that"/"this" is the situation, not a thing ("sort that out", "fix that").
ABSTRACT_VERBS = frozenset("fix sort do correct change handle undo redo repeat mean said try solve".split())

#: Words that open a clause that happens first ("..., once it is on the dish"; "after you put ...").
FIRST_CLAUSE_WORDS = frozenset({"once", "when", "after"})

#: Pronouns that point at a new object through gaze.
DEMONSTRATIVES = frozenset({"this", "that", "these", "those"})
PLURAL_DEMONSTRATIVES = frozenset({"these", "those"})
#: Pronouns that refer back to a target named earlier.
ANAPHORS = frozenset({"it", "them", "they", "its"})
#: Deictic places.
DEICTIC_PLACES = frozenset({"here", "there", "yonder"})

DETERMINERS = frozenset("the a an some any this that these those my your our his her their both each every another "
                        "other same which one two three".split())
INDEFINITES = frozenset({"a", "an", "some", "any"})
OTHER_CUES = frozenset({"other", "another", "second", "different", "remaining", "next"})
SAME_CUES = frozenset({"same"})

#: Number words of a plural mention's count.
COUNT_WORDS = {"two": 2, "both": 2, "three": 3, "four": 4}

#: Prepositions before a destination, a source, and a companion ("with the plate": where it goes when eating).
DEST_PREPS = frozenset("on onto in into to at over above atop upon inside beside next near towards toward".split())
SOURCE_PREPS = frozenset({"from", "out", "off"})
WITH_PREPS = frozenset({"with", "using", "via"})

#: Verbs (and verb phrases by their first word) of each intent; particles follow in PARTICLES.
INTENT_VERBS: dict[str, frozenset[str]] = {
    "pick": frozenset("pick grab take get grasp hold fetch collect seize catch retrieve hand pass give acquire obtain "
                      "snatch nab scoop clasp clutch gimme".split()),
    "put": frozenset("put place set drop lay move bring transfer stack leave position deposit relocate "
                     "serve carry land park slide shift push nudge drag rest plonk pop arrange sit stand plant plop "
                     "pile settle perch zoom scoot shove budge inch swing draw reposition dump".split()),
    "pour": frozenset("pour sprinkle drizzle tip empty spill splash dribble drip trickle".split()),
    "swap": frozenset("swap switch exchange trade interchange reverse".split()),
    "show": frozenset("show point indicate locate find highlight hover identify touch inspect".split()),
    "lift": frozenset("lift raise elevate lower".split()),
    "turn": frozenset("turn rotate twist spin revolve".split()),
    "eat": frozenset("eat have taste try snack dine use tuck devour munch".split()),
}

#: Words that look like verbs but carry no action of their own (the clause's intent comes from elsewhere).
LIGHT_VERBS = frozenset("want wanna would like love need think guess feel am is are was be been being it's i'm "
                        "prefer wish hope please could can will shall should may might must do does did let "
                        "help make go looks look seems".split())

#: Phrases that mean a swap without a swap verb ("the fruits are in the wrong places").
SWAP_CUES = frozenset({"wrong", "mixed", "swapped", "switched", "around", "backwards", "change", "trade"})

#: Clause boundaries: words that start a new step.
SEQUENCE_WORDS = frozenset({"then", "afterwards", "after", "next", "finally", "also", "lastly"})

#: Direction words -> unit offset (up, right, forward) in the DSL's move frame.
DIRECTIONS: dict[str, tuple[float, float, float]] = {
    "up": (1, 0, 0), "upward": (1, 0, 0), "upwards": (1, 0, 0), "higher": (1, 0, 0), "raise": (1, 0, 0),
    "lift": (1, 0, 0), "elevate": (1, 0, 0),
    "down": (-1, 0, 0), "downward": (-1, 0, 0), "downwards": (-1, 0, 0), "lower": (-1, 0, 0),
    "right": (0, 1, 0), "rightward": (0, 1, 0), "rightwards": (0, 1, 0),
    "left": (0, -1, 0), "leftward": (0, -1, 0), "leftwards": (0, -1, 0),
    "forward": (0, 0, 1), "forwards": (0, 0, 1), "ahead": (0, 0, 1), "away": (0, 0, 1),
    "back": (0, 0, -1), "backward": (0, 0, -1), "backwards": (0, 0, -1), "closer": (0, 0, -1),
}

#: Rotation senses: + = counter-clockwise seen from above (the DSL's sign).
CLOCKWISE = frozenset({"clockwise", "cw"})
COUNTER_CLOCKWISE = frozenset({"counterclockwise", "counter-clockwise", "anticlockwise", "anti-clockwise", "ccw"})

#: Common words that are neither targets nor verbs (kept out of the embedding look-ups).
FUNCTION_WORDS = frozenset(
    "the a an some any and or but so then of for by about as if than very really just also too please kindly "
    "now again maybe perhaps think guess i me my mine you your yours we our us he she they them it its this "
    "that these those here there what which who where when how why not no yes okay ok well oh hey hi thanks "
    "thank hungry thirsty better best good nice great fine wrong right left up down forward back more less "
    "little bit lot all both each every another other same one two three four five six seven eight nine ten "
    "first second last next to into onto on in at over from with using off out around near beside under "
    "would could should will can may might must do does did is are was were be been am i'm it's that's "
    "don't want wanna like love need let's let help make go give hand pass get got put take ready "
    "red green blue yellow orange purple pink white black brown big small large tiny middle front rear "
    "closest nearest farthest furthest empty full ripe fresh clean dirty new old whole".split())
