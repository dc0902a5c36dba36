// The generator's own vocabularies (private to src/nlu). Written for this project; the rule parser
// keeps its own lists. Multi-word entries are fine: spans cover every word of an entry.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace droidlet::nlu::vocab {

using Strings = std::vector<std::string>;

/// Block materials of a voxel world (has_block_type values, stop-condition blocks).
inline const Strings kBlocks = {
    "stone", "granite", "polished granite", "diorite", "polished diorite", "andesite", "polished andesite",
    "dirt", "coarse dirt", "grass block", "podzol", "cobblestone", "mossy cobblestone", "oak planks",
    "birch planks", "spruce planks", "jungle planks", "acacia planks", "dark oak planks", "oak log", "birch log",
    "spruce log", "bedrock", "sand", "red sand", "gravel", "gold ore", "iron ore", "coal ore", "diamond ore",
    "emerald ore", "redstone ore", "lapis ore", "glass", "white wool", "red wool", "blue wool", "black wool",
    "sandstone", "red sandstone", "smooth stone", "bricks", "stone bricks", "mossy stone bricks", "obsidian",
    "netherrack", "soul sand", "glowstone", "quartz", "quartz block", "prismarine", "sea lantern", "end stone",
    "purpur block", "terracotta", "white concrete", "gray concrete", "clay", "snow", "ice", "packed ice",
    "pumpkin", "melon", "hay bale", "bookshelf", "gold", "iron", "diamond", "emerald", "lapis", "copper",
    "wood", "oak wood", "birch wood", "brick", "marble", "concrete", "wool", "lava", "water", "magma block",
    "slime block", "honey block", "sponge", "wet sponge", "basalt", "blackstone", "tuff", "calcite", "mud",
    "moss block", "deepslate", "cobbled deepslate", "amethyst", "oak leaves", "birch leaves", "spruce leaves",
    "coal block", "iron block", "gold block", "diamond block", "nether bricks", "red nether bricks", "dried kelp"};

/// Shapes and named structures one can build (singular; plural() derives the rest).
inline const Strings kSchematics = {
    "cube", "sphere", "ball", "tower", "wall", "house", "pyramid", "dome", "arch", "bridge", "hut", "circle",
    "square", "rectangle", "platform", "staircase", "stairs", "fence", "pillar", "statue", "castle", "tunnel",
    "ring", "column", "igloo", "disk", "disc", "triangle", "cylinder", "cone", "prism", "cuboid", "ellipsoid",
    "torus", "hollow cube", "hollow sphere", "empty box", "hollow rectangle", "box", "shed", "barn", "cabin",
    "cottage", "mansion", "temple", "church", "lighthouse", "windmill", "fountain", "garden", "farm",
    "pond", "pool", "road", "path", "railway", "ramp", "slope", "roof", "floor", "gate", "door", "window",
    "chair", "table", "bench", "bed", "throne", "tent", "fort", "fortress", "palace", "skyscraper", "apartment",
    "school", "library", "hospital", "shop", "market", "stadium", "arena", "maze", "labyrinth", "monument",
    "obelisk", "spire", "chimney", "well", "porch", "balcony", "deck", "dock", "pier", "boat", "ship",
    "rocket", "car", "train", "plane", "robot", "snowman", "heart", "star", "letter", "sign", "flag",
    "watch tower", "tree house", "nether portal", "guard tower", "bird house", "dog house", "water tower",
    "stone wall", "train station", "fire station", "town hall", "treehouse", "greenhouse", "warehouse",
    "factory", "kitchen", "bedroom", "bathroom", "attic", "basement", "cellar", "courtyard", "hallway",
    "stage", "podium", "altar", "beacon", "lamp post", "archway", "doorway", "staircase railing", "bunker",
    "wall segment", "corridor", "hill", "mountain", "island", "volcano", "cave entrance"};

/// Things that can be pointed at, fetched or asked about (besides schematics and mobs).
inline const Strings kThings = {
    "chair", "table", "cup", "mug", "ball", "toy", "book", "lamp", "sofa", "couch", "bed", "desk", "box",
    "bottle", "plant", "flower", "tree", "bush", "rock", "apple", "banana", "phone", "laptop", "keyboard",
    "pen", "pencil", "remote", "shoe", "hat", "bag", "backpack", "jacket", "sweater", "blanket", "pillow",
    "plate", "bowl", "spoon", "fork", "knife", "clock", "picture", "painting", "mirror", "door", "window",
    "fridge", "oven", "sink", "toilet", "television", "tv", "monitor", "speaker", "key", "keys", "wallet",
    "umbrella", "basket", "bucket", "torch", "sword", "shovel", "pickaxe", "axe", "chest", "barrel", "ladder",
    "sign", "banner", "carpet", "rug", "shelf", "cabinet", "drawer", "statue", "block", "cube", "sphere"};

/// Creatures (singular, plural).
inline const std::vector<std::pair<std::string, std::string>> kMobs = {
    {"sheep", "sheep"}, {"pig", "pigs"}, {"cow", "cows"}, {"chicken", "chickens"}, {"horse", "horses"},
    {"rabbit", "rabbits"}, {"llama", "llamas"}, {"cat", "cats"}, {"zombie", "zombies"}, {"spider", "spiders"},
    {"villager", "villagers"}, {"bee", "bees"}, {"wolf", "wolves"}, {"fox", "foxes"}, {"parrot", "parrots"},
    {"skeleton", "skeletons"}, {"creeper", "creepers"}, {"enderman", "endermen"}, {"slime", "slimes"},
    {"witch", "witches"}, {"bat", "bats"}, {"squid", "squids"}, {"dolphin", "dolphins"}, {"turtle", "turtles"},
    {"panda", "pandas"}, {"polar bear", "polar bears"}, {"mooshroom", "mooshrooms"}, {"donkey", "donkeys"},
    {"mule", "mules"}, {"ocelot", "ocelots"}, {"goat", "goats"}, {"frog", "frogs"}, {"axolotl", "axolotls"},
    {"iron golem", "iron golems"}, {"snow golem", "snow golems"}, {"ghast", "ghasts"}, {"blaze", "blazes"},
    {"zombie villager", "zombie villagers"}, {"cave spider", "cave spiders"}, {"magma cube", "magma cubes"},
    {"wither skeleton", "wither skeletons"}, {"skeleton horse", "skeleton horses"}, {"pillager", "pillagers"},
    {"husk", "husks"}, {"stray", "strays"}, {"drowned", "drowned"}, {"phantom", "phantoms"},
    {"guardian", "guardians"}, {"vindicator", "vindicators"}, {"evoker", "evokers"}, {"salmon", "salmon"},
    {"cod", "cod"}, {"duck", "ducks"}, {"dog", "dogs"}, {"puppy", "puppies"}, {"kitten", "kittens"},
    {"piglin", "piglins"}, {"hoglin", "hoglins"}, {"strider", "striders"}, {"endermite", "endermites"}};

/// Size words; an intensifier may precede them.
inline const Strings kSizes = {"tiny", "small", "little", "big", "large", "huge", "gigantic", "medium",
                               "medium sized", "enormous", "massive", "giant", "teeny", "mini"};
/// Only these take an intensifier ("very tiny").
inline const Strings kIntensifiers = {"very", "really", "super", "extremely", "quite"};
/// Colour words.
inline const Strings kColours = {"red", "blue", "green", "yellow", "orange", "purple", "black", "white",
                                 "brown", "pink", "grey", "gray", "cyan", "magenta", "lime", "violet",
                                 "gold", "silver", "dark blue", "light blue", "dark green", "light grey"};
/// Other adjectives used as tags.
inline const Strings kTags = {"fluffy", "shiny", "pretty", "ugly", "old", "scary", "cool", "soft", "special",
                              "crooked", "fuzzy", "bumpy", "blurry", "smooth", "rough", "strange", "weird",
                              "beautiful", "broken", "new", "ancient", "haunted", "cozy", "messy", "neat",
                              "spooky", "funny", "cute", "dangerous", "important", "favorite", "precious",
                              "hollow", "solid", "wobbly", "twisted", "lovely", "boring", "awesome", "fancy",
                              "tall", "short", "wide", "narrow", "thin", "thick", "long", "broad", "round",
                              "curved", "sharp", "deep", "flat", "square", "pointy", "straight", "bent"};
/// Names people give things (has_name of a tagged object, receivers).
inline const Strings kPeople = {"alice", "bob", "mary", "john", "sam", "alex", "emma", "noah", "olivia", "liam",
                                "maria", "david", "sarah", "james", "kim", "lee", "anna", "tom", "lucy", "max"};
/// Dance-ish verbs usable as a dance name.
inline const Strings kDances = {"dance", "jump", "hop", "spin", "fly", "wave", "nod", "bounce", "wiggle",
                                "twirl", "shake", "skip", "leap", "bob", "sway", "boogie", "shimmy", "wobble"};
/// Chit-chat: what people say that needs no action.
inline const Strings kChat = {
    "hello", "hi", "hi there", "hey", "good morning", "good evening", "good night", "how are you",
    "how are you doing today", "what a nice day", "the weather is nice today", "it is raining outside",
    "i like pizza", "i am hungry", "i am tired", "i am bored", "see you later", "goodbye", "bye", "thanks",
    "thank you", "thank you so much", "that movie was great", "where did you grow up", "i do n't know",
    "tell me a joke", "nice to meet you", "my dog is sleeping", "my name is alex", "what is your name",
    "who are you", "do you like music", "i love this song", "what time is it", "are you a robot",
    "you are funny", "that is so funny", "lol", "haha", "ok", "okay", "sure", "maybe later", "i think so",
    "whatever you say", "i have to go now", "let me think about it", "i had a long day", "it is so cold",
    "my sister is coming over", "he said he would call", "she never listens to me", "we should talk",
    "i can not believe it", "that is not what i meant", "are you serious", "no way", "really",
    "i will be right back", "what do you think about cats", "i miss my friends", "the food was terrible",
    "how old are you", "do you have a family", "i am learning to code", "my car broke down again",
    "happy birthday", "congratulations", "sorry about that", "excuse me", "you look nice today",
    "what did you have for breakfast", "where is the party tonight", "the game starts at eight",
    "i lost my keys yesterday", "this is boring", "why is the sky blue", "do you dream", "i am so happy",
    "we went to the beach", "he is my best friend", "i need a vacation", "it was nice talking to you",
    "you make me laugh", "you are the best", "that sounds like a plan", "forget it", "never mind",
    "what is the meaning of life", "i hate mondays", "did you watch the news", "the train was late"};

/// Pieces of everyday talk for composed chit-chat (people, verbs, things, fillers).
inline const Strings kTalkSubjects = {"i", "you", "he", "she", "we", "they", "my mother", "your father", "my brother",
                                      "his sister", "the doctor", "the police", "nobody", "everybody", "somebody",
                                      "my wife", "her husband", "the kids", "my boss", "our teacher", "that guy",
                                      "the old man", "my friend", "your uncle", "the captain", "the lawyer"};
inline const Strings kTalkPredicates = {
    "want to go home", "never told me", "love her", "have to leave now", "know what you mean", "did n't do it",
    "think it 's over", "ca n't stay here", "were right about him", "need some money", "lost the game",
    "saw him yesterday", "make me sick", "said yes", "got married last year", "work too hard", "is lying",
    "wo n't listen", "called last night", "owe me twenty bucks", "broke my heart", "left town", "is waiting outside",
    "'s been betrayed", "will be fine", "does n't care", "'m sorry", "'re late again", "'ve been here before",
    "forgot my birthday", "is a good man", "was in the army", "ca n't sleep", "hate this place", "like your shirt",
    "took the car", "is getting worse", "made a mistake", "is not my problem", "was born in ohio", "want the truth",
    "remember that night", "sold the house", "drink too much", "need a doctor", "is coming with us",
    "do n't understand", "never liked him", "wanted to tell you", "lost my job", "is my best friend",
    "are in trouble", "should call her", "went to the store", "might be right", "got a letter", "feel terrible",
    "can do better", "is too young", "has a gun", "is on the phone", "kept the money", "saved my life"};
inline const Strings kTalkQuestions = {
    "what are you talking about", "why did you do that", "where were you last night", "how could you",
    "who told you that", "is it true", "are you okay", "do you love me", "what happened", "what do you want",
    "what 's wrong", "who is she", "why not", "how much is it", "what did he say", "are you sure",
    "can i help you", "what time is the meeting", "where is everybody", "did you hear that", "what the hell",
    "is that all", "how was your day", "are you kidding me", "what 's your problem", "who are they",
    "when did this happen", "why would i do that", "what 's going on here", "do you remember me",
    "is he dead", "where 'd you get that", "what does it mean", "how did you know", "are we there yet"};
inline const Strings kTalkFillers = {"oh", "well", "yeah", "no", "so", "look", "listen", "hey", "okay", "man",
                                     "god", "honey", "sir", "ma'am", "dude", "mister", "you know", "i mean",
                                     "oh my god", "jesus", "come on", "right", "sure", "please", "sorry", "but",
                                     "and", "anyway", "alright", "of course", "thank god", "damn", "wow", "huh"};
inline const Strings kTalkNames = {"jack", "kate", "joe", "frank", "susan", "eddie", "harry", "nancy", "walter",
                                   "rose", "charlie", "helen", "mike", "betty", "ray", "grace", "vincent", "lou"};

}  // namespace droidlet::nlu::vocab
